#pragma once
// LidarWeather: the media of a worlds::Weather as the LiDAR sees them at its near-infrared band
// (docs/method.md "LiDAR in weather"). Powers are in the LiDAR model's relative units, those of a
// Lambertian target filling the beam: P = rho cos(theta) / r^2, so that rho = pi beta_0 for a hard
// target of backscatter beta_0 (1/sr) (Hahner et al., ICCV 2021, eq. 9).
//  - Extinction: hard returns are multiplied by the two-way transmission
//    T^2(r) = exp(-2 integral_0^r alpha), alpha the sum of fog (ln 20 / MOR), precipitation
//    (Q_ext pi/4 integral N(D) D^2 dD) and dust inside its clouds (3 Q_ext C / (2 rho_p d)).
//  - Soft returns of fog and dust (Hahner et al. 2021, eqs. 3-11): the received power at range R
//    is P(R) = pi integral_0^{c tau_H} sin^2(pi u / (c tau_H)) beta(R-u) xi(R-u) T^2(R-u) / (R-u)^2
//    du, the sin^2 pulse of half-power width tau_H folded with the medium's backscatter beta
//    (1/(m sr)); xi is the transmitter-receiver overlap. Its maximum in front of the target is
//    the medium's candidate return.
//  - Falling snow and rain (Kilic et al. 2021, LISA; Hahner et al., CVPR 2022): particles of an
//    exponential size distribution N(D) = N0 exp(-Lambda D) are drawn inside each beam's Gaussian
//    profile, only where one could be detected: a particle of diameter D at range r and lateral
//    offset x intercepts the fraction f = (pi D^2 / 4) exp(-x^2 / 2 s^2) / (2 pi s^2) of the beam,
//    s^2 = s_0^2 + (sigma_theta r)^2 (the beam leaves the sensor s_0 wide and spreads by its
//    divergence), and returns P = rho_p f / r^2. With the floor P_f and A = rho_p D^2 / (8 r^2 P_f)
//    the detectable disc is x^2 < 2 s^2 ln(A / s^2); the expected count per beam, lambda =
//    integral N(D) integral pi x_max^2 dr dD, and its distribution over (D, r) are tabulated once
//    per weather. A Poisson count is drawn per beam, each particle's (D, r) from the table and x^2
//    uniform on its disc. Drawn particles shadow the beam behind them by f; the shadows of the
//    undrawn ones are in alpha (their expectation is subtracted from alpha so that the mean
//    optical depth is alpha r).
// A LidarWeather is read-only after construction; per-beam state lives in BeamMedium.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "autonomy/common/random.hpp"
#include "autonomy/common/serialize.hpp"
#include "worlds/weather.hpp"

namespace rtr::sensors {

struct LidarWeatherConfig {
  /// Two-way extinction exp(-2 integral alpha dr) of the returns of surfaces and particles.
  bool attenuation = true;
  /// The soft returns of fog and dust: where one outshines the attenuated hard return (and the
  /// floor), the point moves to the medium's range (Hahner et al. 2021).
  bool backscatter = true;
  /// Snow flakes and rain drops drawn inside each beam's cone; the first one above the floor is
  /// the return (LISA), those in front of a surface shadow it.
  bool particles = true;
  /// Which of a beam's returns above the floor is reported when a particle is among them: the
  /// strongest (default: what the OS1 reports in its single-return mode, Ouster's firmware user
  /// manual, "strongest return"; dual-return firmware adds the second strongest) or the first
  /// (LISA, Kilic et al. 2021, for a first-return sensor).
  bool strongest_return = true;
  /// Half-power width tau_H of the sin^2 pulse (Hahner et al. 2021 use 20 ns for their LiDAR;
  /// Ouster publishes none).
  double pulse_half_power_width_ns = 20.0;
  /// Transmitter-receiver overlap xi(R): 0 up to overlap_zero_m, rising linearly to 1 at
  /// overlap_full_m (the form of Hahner et al. 2021 eq. 6). 0.8 m: the OS1 reports nothing
  /// closer (datasheet minimum range); the 0.2 m ramp is an assumption.
  double overlap_zero_m = 0.8;
  double overlap_full_m = 1.0;
  /// Fog backscatter beta = fog_backscatter_times_mor / MOR in 1/(m sr) (Hahner et al. 2021:
  /// 0.046, range 0.023-0.092).
  double fog_backscatter_times_mor = 0.046;
  /// Dust: extinction efficiency of particles much larger than the wavelength (Q_ext -> 2, the
  /// extinction paradox; Bohren and Huffman 1983, §4.4) and the particles' density (quartz and
  /// soil minerals, 2.6 g/cm^3).
  double dust_extinction_efficiency = 2.0;
  double dust_particle_density_kgpm3 = 2600.0;
  /// Dust backscatter beta = alpha / S, the extinction-to-backscatter (lidar) ratio of mineral
  /// dust, about 55 sr (Mueller et al. 2007, J. Geophys. Res. 112, D16202).
  double dust_lidar_ratio_sr = 55.0;
  /// Extinction efficiency of snow flakes and rain drops (>> wavelength: 2).
  double precipitation_extinction_efficiency = 2.0;
  /// Snow flakes: Lambertian with the near-infrared reflectance of fresh snow (about 0.9 at
  /// 865 nm; Warren 1982, Rev. Geophys. 20, 67-89).
  double snow_reflectivity = 0.9;
  /// Rain drops: a water sphere's specular backscatter, the Fresnel reflectance at normal
  /// incidence ((n - 1) / (n + 1))^2 = 0.02 (n = 1.33) spread over 4 pi instead of a Lambertian
  /// disc's pi: rho = 0.02 / 4 (geometric optics; the glory is left out).
  double rain_reflectivity = 0.005;

  template <class Archive>
  void serialize(Archive& a) {
    RTR_FIELD(a, attenuation, "two-way extinction of returns by fog, dust and precipitation");
    RTR_FIELD(a, backscatter, "soft returns of fog and dust (spurious near points)");
    RTR_FIELD(a, particles, "snow flakes and rain drops drawn in each beam's cone");
    RTR_FIELD(a, strongest_return,
              "report the strongest return of particles, medium and surface, as the OS1 does (off: "
              "the first)");
    RTR_FIELD(a, pulse_half_power_width_ns,
              "half-power width of the sin^2 pulse (Hahner et al. 2021: 20 ns)");
    RTR_FIELD(a, overlap_zero_m, "range below which the receiver sees no backscatter");
    RTR_FIELD(a, overlap_full_m, "range from which transmitter and receiver overlap fully");
    RTR_FIELD(a, fog_backscatter_times_mor,
              "fog backscatter beta times MOR, 1/sr (Hahner et al. 2021: 0.046)");
    RTR_FIELD(a, dust_extinction_efficiency, "dust particles' extinction efficiency (large: 2)");
    RTR_FIELD(a, dust_particle_density_kgpm3, "density of the dust particles (minerals: 2600)");
    RTR_FIELD(a, dust_lidar_ratio_sr, "dust extinction-to-backscatter ratio (mineral dust: 55 sr)");
    RTR_FIELD(a, precipitation_extinction_efficiency,
              "extinction efficiency of flakes and drops (large: 2)");
    RTR_FIELD(a, snow_reflectivity, "Lambertian reflectivity of a snow flake (fresh snow: 0.9)");
    RTR_FIELD(a, rain_reflectivity,
              "equivalent Lambertian reflectivity of a rain drop (Fresnel 0.02 / 4)");
  }
  void validate() const;
};

/// What the weather needs to know of the sensor.
struct LidarWeatherOptics {
  double beam_sigma_rad = 0.0;      ///< Standard deviation of the Gaussian beam (FWHM / 2.3548).
  double beam_waist_sigma_m = 0.0;  ///< Its standard deviation where it leaves the sensor.
  double floor_power = 0.0;         ///< Detection floor, relative units (rho / r^2).
  double min_range_m = 0.0;
  double max_range_m = 0.0;
};

/// The medium along one beam (its central ray): the dust clouds it crosses.
struct BeamMedium {
  struct Segment {
    double enter_m, exit_m, alpha_per_m, beta_per_m_sr;
    int cloud;  // index in Weather::dust
  };
  std::vector<Segment> dust;
};

/// A candidate return of the medium: the maximum of P(R) in front of the target, at range_m;
/// width_ratio is its full width at half maximum over the pulse's (c tau_H / 2), what its range
/// noise scales with.
struct SoftReturn {
  double power = 0.0;
  double range_m = 0.0;
  double width_ratio = 1.0;
};

struct WeatherParticle {
  double range_m;
  double power;     ///< Received power, attenuated.
  double fraction;  ///< Fraction of the beam it intercepts (its shadow).
};

class LidarWeather {
 public:
  /// Validates `config`; `weather` must be valid.
  LidarWeather(const worlds::Weather& weather, const LidarWeatherConfig& config,
               const LidarWeatherOptics& optics);

  /// Anything along the beams (a wet or snowy ground alone is not).
  bool active() const { return active_; }
  bool hasParticles() const { return config_.particles && lambda_draw_ > 0.0; }

  /// The dust clouds crossed by the ray origin + r direction (unit, world), t_s after the drive's
  /// start.
  void beamMedium(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_s,
                  BeamMedium& out) const;
  /// Two-way transmission T^2(r) of the smooth media (1 with attenuation off).
  double twoWayTransmission(const BeamMedium& medium, double range_m) const;
  /// The strongest soft return of fog and dust at ranges below limit_m (power 0: none).
  SoftReturn softReturn(const BeamMedium& medium, double limit_m) const;
  /// Appends the particles drawn in front of limit_m, sorted by range.
  void drawParticles(Rng& rng, const BeamMedium& medium, double limit_m,
                     std::vector<WeatherParticle>& out) const;

  // The analytic quantities (for tests and docs).
  double fogExtinction_per_m() const { return alpha_fog_; }
  double fogBackscatter_per_m_sr() const { return beta_fog_; }
  /// Precipitation extinction Q_ext pi/4 integral N(D) D^2 dD.
  double precipitationExtinction_per_m() const { return alpha_precip_; }
  /// Extinction of dust of this concentration and particle diameter.
  double dustExtinction_per_m(const worlds::DustCloud& cloud) const;
  /// Expected particles per beam in the detectable cone over all ranges (lambda above).
  double particlesPerBeam() const { return lambda_draw_; }
  /// Size distribution N0 (1/(m^3 mm)) and Lambda (1/mm) of the precipitation.
  double sizeN0() const { return n0_; }
  double sizeLambda_per_mm() const { return lambda_mm_; }
  double particleReflectivity() const { return rho_particle_; }
  /// xi(R).
  double overlap(double range_m) const;

 private:
  struct Kernel {
    double step_m = 0.0;
    std::vector<double> w;  // w[m-1] = sin^2(pi (m - 1/2) step / (c tau_H)), m = 1..size
  };
  // The soft return of a medium filling [0, inf) on a fine grid: its running maximum over [0, R]
  // and where that lies (the medium behind a target at R is not lit), and the full peak's width.
  struct SoftTable {
    std::vector<double> max_power, max_range;
    double peak_range_m = 0.0, width_ratio = 1.0;
    bool empty() const { return max_power.empty(); }
  };
  Kernel makeKernel(double step_m) const;
  SoftTable makeSoftTable(double alpha_per_m, double beta_per_m_sr) const;
  SoftReturn lookUp(const SoftTable& table, double limit_m) const;
  SoftReturn segmentSoftReturn(const Kernel& kernel, double enter_m, double exit_m,
                               double beta_per_m_sr, double tau_enter, double alpha_per_m,
                               double limit_m) const;
  double dustDepth(const BeamMedium& medium, double range_m) const;
  double drawnShadowDepth(double range_m) const;
  // The beam's variance s^2(r) and the squared radius of the disc where a particle of diameter
  // d_m at range r is above the floor (0: nowhere).
  double beamVariance(double r) const;
  double detectableDisc2(double d_m, double r) const;
  void makeParticleTables();

  LidarWeatherConfig config_;
  LidarWeatherOptics optics_;
  std::vector<worlds::DustCloud> dust_;
  bool active_ = false;
  double pulse_length_m_ = 0.0;  // c tau_H
  double alpha_fog_ = 0.0, beta_fog_ = 0.0;
  double alpha_precip_ = 0.0;
  // Fog soft return on a grid: running maximum over [0, R] and where it is.
  Kernel fog_kernel_, dust_kernel_;
  SoftTable fog_table_;
  // Per dust cloud, for beams that start inside it (fog and precipitation included).
  std::vector<SoftTable> dust_tables_;
  // Precipitation: N(D) = n0_ exp(-lambda_mm_ D); lambda_draw_ particles per beam.
  double n0_ = 0.0, lambda_mm_ = 1.0, rho_particle_ = 0.0, lambda_draw_ = 0.0;
  double exp_minus_lambda_ = 1.0;
  // The detectable particles' distribution over cells (D_i, r_j), D = (i + 1/2) d_step,
  // r = r0 + (j + 1/2) r_step, index i * r_cells + j, as a Walker alias table (Vose 1991): cell
  // k is drawn with probability (keep_[k] + sum of keep-complements aliased to k) / cells, O(1).
  double d_step_m_ = 0.0, r_step_m_ = 0.0;
  int r_cells_ = 0;
  std::vector<float> keep_;
  std::vector<std::int32_t> alias_;
  // Expected optical depth of the drawn particles' shadows in front of r0 + j r_step.
  std::vector<double> shadow_depth_;
};

}  // namespace rtr::sensors
