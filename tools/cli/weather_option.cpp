#include "tools/cli/weather_option.hpp"

#include <cstdlib>
#include <sstream>

#include "autonomy/common/config_error.hpp"

namespace rtr::cli {
namespace {

constexpr const char* kExpected =
    "expected comma-separated KIND:VALUE items: fog:<visibility m>, snow:<mm/h>, rain:<mm/h>, "
    "dust:<g/m^3>, ground:dry|wet|snow, temperature:<deg C> (e.g. fog:30 or "
    "snow:2.5,ground:snow,temperature:-3)";

double number(const std::string& text, const std::string& key, const std::string& item) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw ConfigError(key, "'" + item + "': '" + text + "' is not a number; " + kExpected);
  }
  return v;
}

worlds::GroundState groundState(const std::string& text, const std::string& key,
                                const std::string& item) {
  for (const auto& n : enumNames(worlds::GroundState{})) {
    if (n.name == text) return n.value;
  }
  throw ConfigError(key, "'" + item + "': unknown ground state '" + text + "' (dry, wet or snow)");
}

}  // namespace

worlds::Weather parseWeatherOption(const std::string& spec, const worlds::WorldDescription& world,
                                   const Vec2& dust_center, const std::string& key) {
  worlds::Weather w;
  std::istringstream items(spec);
  std::string item;
  bool any = false;
  while (std::getline(items, item, ',')) {
    any = true;
    const auto colon = item.find(':');
    if (colon == std::string::npos) throw ConfigError(key, "'" + item + "': " + kExpected);
    const std::string kind = item.substr(0, colon);
    const std::string value = item.substr(colon + 1);
    if (kind == "fog") {
      w.fog.visibility_m = number(value, key, item);
    } else if (kind == "snow" || kind == "rain") {
      w.precipitation.kind =
          kind == "snow" ? worlds::PrecipitationKind::kSnow : worlds::PrecipitationKind::kRain;
      w.precipitation.rate_mmph = number(value, key, item);
    } else if (kind == "dust") {
      worlds::DustCloud cloud;
      cloud.name = "cloud";
      cloud.center = dust_center;
      cloud.mass_concentration_gpm3 = number(value, key, item);
      cloud.ground_z_m =
          world.terrain.nx > 0 ? world.terrain.height(dust_center.x(), dust_center.y()) : 0.0;
      w.dust.push_back(cloud);
    } else if (kind == "ground") {
      w.ground = groundState(value, key, item);
    } else if (kind == "temperature") {
      w.temperature_c = number(value, key, item);
    } else {
      throw ConfigError(key, "'" + item + "': unknown kind '" + kind + "'; " + kExpected);
    }
  }
  if (!any) throw ConfigError(key, std::string("empty; ") + kExpected);
  w.validate(key);
  return w;
}

}  // namespace rtr::cli
