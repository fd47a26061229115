// PLACEHOLDER until the config helper lands.
#include "uavnav/core/config_io.hpp"

namespace uavnav {
Config make_config(const std::string&, const std::vector<std::string>&) { return Config{}; }
}  // namespace uavnav
