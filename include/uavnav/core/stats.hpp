// Summary statistics over independent runs (episodes, seeds).
#pragma once

#include <span>

namespace uavnav {

struct MeanCi {
  double mean = 0.0;
  double ci95_half_width = 0.0;  // Student-t 95% interval half width; 0 when n < 2
  int n = 0;
};

// Mean and 95% confidence interval (two-sided Student t with n-1 degrees of freedom).
MeanCi mean_ci95(std::span<const double> values);

// Two-sided 95% Student-t critical value for `dof` degrees of freedom (dof >= 1).
double student_t95(int dof);

}  // namespace uavnav
