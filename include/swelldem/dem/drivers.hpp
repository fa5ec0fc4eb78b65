// dem/drivers.hpp — the swelling drivers and their registry.
//
// A driver runs the swelling phase of an oedometer: it drives x from 0 to
// x_end = x_end_fraction * x_max, calling the growth hook (eqs. 1, 2), the
// guards and the recorder. Each driver lives in its own file:
//  * rate (src/dem/driver_rate.cpp): the paper's procedure, x = x_max (1 - e^(-s/tau))
//    (eq. 3) with s the step count, growth applied after every step;
//  * quasi_static (src/dem/driver_quasi_static.cpp): x in increments, each followed by
//    a relaxation until the unbalanced-force ratio is below qs_tolerance and the plate
//    has stopped, both read every qs_check_every steps. The ratio measures acceleration,
//    not speed: it is low while the packing still glides. A column taller than it is
//    wide keeps pushing the plate up at a steady speed long after the ratio is met (a
//    25 mm column of 16 000 grains: met at 0.7 mm of a part's rise, still rising at
//    0.1 m/s at 1.7 mm), the ratio then only recording the plate's force fluctuating
//    about F. So the plate's travel over the last check window must also be at most
//    qs_tolerance times its largest travel since the growth (at least h dr/r of the x
//    increment): a column of any height gliding at a steady speed meets it only once it
//    has glided 1/qs_tolerance windows (docs/accuracy.md).
//    qs_check_every is that window too; the default keeps a 100-step floor on purpose
//    (reading the ratio every 10 steps ended relaxations early and biased the curve;
//    docs/benchmarks.md).
// drivers() is the one registry: scene files name a driver by its `name`,
// `--help` lists the summaries, make_driver() constructs it.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace swelldem::dem {

struct Oedometer;
class Recorder;

// Past the file boundary a driver is this enum.
enum class Driver { rate, quasi_static };

class SwellingDriver {
 public:
  virtual ~SwellingDriver() = default;
  // Drives x from 0 to the recorder's x_end, recording curve points.
  virtual void run(Oedometer& o, Recorder& rec) = 0;
};

struct DriverInfo {
  Driver driver;
  std::string_view name;
  std::string_view summary;
  std::unique_ptr<SwellingDriver> (*make)();
};
// Every registered driver, in enum order.
const std::vector<DriverInfo>& drivers();

// Throws InputError listing the known names when `name` is not one.
Driver driver_from_name(std::string_view name);
std::string_view to_string(Driver driver);
std::vector<std::string> driver_names();
std::unique_ptr<SwellingDriver> make_driver(Driver driver);

// The drivers' factories (one file each), listed in drivers().
std::unique_ptr<SwellingDriver> make_rate_driver();
std::unique_ptr<SwellingDriver> make_quasi_static_driver();

}  // namespace swelldem::dem
