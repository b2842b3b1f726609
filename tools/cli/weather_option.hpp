#pragma once
// The weather of a command-line option: comma-separated KIND:VALUE items,
//   fog:<visibility m>  snow:<mm/h>  rain:<mm/h>  dust:<g/m^3>  ground:dry|wet|snow
//   temperature:<deg C>
// e.g. "fog:30", "snow:2.5,ground:snow,temperature:-3". A dust item is a cloud of that mass
// concentration with worlds::DustCloud's default extent, standing on the terrain at
// `dust_center`. Used by `rtr bench lidar --weather` and `rtr weather scans --weather`.
#include <string>

#include "autonomy/common/lie_types.hpp"
#include "worlds/weather.hpp"
#include "worlds/world_description.hpp"

namespace rtr::cli {

/// Throws ConfigError naming `key` (the option) and the item for a malformed item, an unknown
/// kind or a value outside its physical range (worlds::Weather::validate).
worlds::Weather parseWeatherOption(const std::string& spec, const worlds::WorldDescription& world,
                                   const Vec2& dust_center, const std::string& key);

}  // namespace rtr::cli
