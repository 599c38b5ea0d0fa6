// auvgrav calc tilt | level | rotation: the seed paper's tilt-from-gravity formulas, static levelling
// (pitch/roll) and the external alignment matrix Yaw·Roll·Pitch. See models/tilt.hpp, models/rotation.hpp.

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/rotation.hpp"
#include "auvgrav/models/tilt.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"

#include <Eigen/LU>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace auvgrav::cli {
namespace {

Eigen::Vector3d parse_reading(const std::string& text, const char* option) {
  const std::vector<double> v = parse_number_list(text, 3, option);
  const Eigen::Vector3d a(v[0], v[1], v[2]);
  if ((a.array() == 0.0).all()) throw UsageError(std::string(option) + ": the zero vector has no direction");
  return a;
}

std::vector<double> row_major(const Eigen::Matrix3d& m) {
  std::vector<double> out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.push_back(m(i, j));
  }
  return out;
}

}  // namespace

void add_calc_tilt(CLI::App& calc, Context& ctx) {
  struct Opts {
    std::string start, end;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = calc.add_subcommand(
      "tilt",
      "Tilt angles from two aligned triax readings (seed paper, \"Calculation of Horizontal Tilts\"): "
      "theta_x = asin(AX/V), theta_y = asin(AY/V), theta_z = acos(AZ/V), theta_hp = hypot(theta_x, theta_y) at "
      "the start, and the linearised tilts dtheta_* from start to end, all in rad; V = |start| (m/s^2)");
  sub->add_option("--start", o->start, "Start reading AX,AY,AZ in m/s^2 (sensor axes X east, Y north, Z up)")
      ->required();
  sub->add_option("--end", o->end, "End reading AX,AY,AZ in m/s^2 (drift corrected)")->required();
  add_json_flag(*sub, ctx.json);
  sub->callback([o, &ctx] {
    const Eigen::Vector3d start = parse_reading(o->start, "--start");
    const Eigen::Vector3d end = parse_reading(o->end, "--end");
    models::TiltChange c{};
    try {
      c = models::tilt_change(start, end);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--start: ") + e.what());  // the only remaining failure: start on an axis
    }
    ctx.report.add("v_start_mps2", c.start.v_mps2, "m/s^2");
    ctx.report.add("theta_x_rad", c.start.theta_x_rad, "rad");
    ctx.report.add("theta_y_rad", c.start.theta_y_rad, "rad");
    ctx.report.add("theta_z_rad", c.start.theta_z_rad, "rad");
    ctx.report.add("theta_hp_rad", c.start.theta_hp_rad, "rad");
    ctx.report.add("dtheta_x_rad", c.dtheta_x_rad, "rad");
    ctx.report.add("dtheta_y_rad", c.dtheta_y_rad, "rad");
    ctx.report.add("dtheta_z_rad", c.dtheta_z_rad, "rad");
    ctx.report.add("dtheta_hp_rad", c.dtheta_hp_rad, "rad");
  });
}

void add_calc_level(CLI::App& calc, Context& ctx) {
  struct Opts {
    double ax = 0, ay = 0, az = 0;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = calc.add_subcommand(
      "level",
      "Pitch and roll that level a static reading (seed appendix): pitch = atan2(ay, az) about X, roll = "
      "atan2(ax, hypot(ay, az)) about Y; matrix = Roll*Pitch (row-major, 9 numbers), levelled = matrix*a "
      "(m/s^2, = (0, 0, |a|))");
  sub->add_option("--ax", o->ax, "Static specific force along X, m/s^2")->required()->check(finite());
  sub->add_option("--ay", o->ay, "Static specific force along Y, m/s^2")->required()->check(finite());
  sub->add_option("--az", o->az, "Static specific force along Z, m/s^2")->required()->check(finite());
  add_json_flag(*sub, ctx.json);
  sub->callback([o, &ctx] {
    const Eigen::Vector3d f(o->ax, o->ay, o->az);
    if ((f.array() == 0.0).all()) throw UsageError("--ax, --ay, --az: the zero vector cannot be levelled");
    const models::Levelling lv = models::level_from_static(f);
    ctx.report.add("pitch_rad", lv.pitch_rad, "rad");
    ctx.report.add("pitch_deg", deg_from_rad(lv.pitch_rad), "deg");
    ctx.report.add("roll_rad", lv.roll_rad, "rad");
    ctx.report.add("roll_deg", deg_from_rad(lv.roll_rad), "deg");
    ctx.report.add("matrix", row_major(lv.matrix));
    ctx.report.add("levelled_mps2", std::vector<double>{lv.levelled.x(), lv.levelled.y(), lv.levelled.z()}, "m/s^2");
  });
}

void add_calc_rotation(CLI::App& calc, Context& ctx) {
  struct Opts {
    double pitch_rad = 0, roll_rad = 0, yaw_rad = 0;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = calc.add_subcommand(
      "rotation",
      "External alignment matrix Yaw(alpha)*Roll(phi)*Pitch(theta) (seed appendix; computed as the product, "
      "pitch applied first), row-major 9 numbers, and its determinant");
  sub->add_option("--pitch-rad", o->pitch_rad, "Pitch theta about X (y-z plane), rad")->required()->check(finite());
  sub->add_option("--roll-rad", o->roll_rad, "Roll phi about Y (x-z plane), rad")->required()->check(finite());
  sub->add_option("--yaw-rad", o->yaw_rad, "Yaw alpha about Z (x-y plane), rad")->required()->check(finite());
  add_json_flag(*sub, ctx.json);
  sub->callback([o, &ctx] {
    const Eigen::Matrix3d R = models::alignment_matrix(o->pitch_rad, o->roll_rad, o->yaw_rad);
    ctx.report.add("matrix", row_major(R));
    ctx.report.add("det", R.determinant());
  });
}

}  // namespace auvgrav::cli
