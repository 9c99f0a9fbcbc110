// The MJCF export run by MuJoCo (io/mjcf.hpp, docs/drawing.md): the model loads,
// is assembled at qpos0, its bodies carry the description's masses and
// inertias, and driven along the paper's motion (the servo hinges by their
// position actuators, the rotor by its own) it agrees with the library's
// direct kinematics and blade pitch at MuJoCo's own servo angles and rotor
// azimuth, and its actuators' torques agree with the library's inverse
// dynamics at MuJoCo's own state. Measured: the equality constraints'
// residual (MuJoCo enforces them softly), the rods' length error at the
// balls' sites, the plate pose, the blade pitches, the guide's yaw, the
// servos' and the rotor's tracking and the torques; printed, and compared
// with docs/drawing.md's table at its printed precision.
//
// Built when MuJoCo (Debian's libmujoco-dev) is found; a build without it
// says so in the test mjcf.mujoco_found (tests/CMakeLists.txt).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>

#include "support/doc_text.hpp"
#include "swashplate/analysis/scenario.hpp"
#include "swashplate/analysis/simulation.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/mechanism_points.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/io/mjcf.hpp"
#include "swashplate/io/templates.hpp"


namespace sw = swashplate;

namespace {

struct Loaded {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::string error;
  ~Loaded() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

// MuJoCo 2.2 reads models from files (or a VFS): a temporary file.
void load(const std::string& xml, Loaded& out) {
  char path[] = "/tmp/swashplate_mjcf_XXXXXX.xml";
  const int fd = ::mkstemps(path, 4);
  ASSERT_GE(fd, 0);
  ::close(fd);
  std::ofstream(path) << xml;
  char err[1000] = "";
  out.m = mj_loadXML(path, nullptr, err, sizeof err);
  ::unlink(path);
  out.error = err;
  ASSERT_NE(out.m, nullptr) << out.error << "\n" << xml;
  out.d = mj_makeData(out.m);
}

int qpos(const mjModel* m, const std::string& joint) {
  const int j = mj_name2id(m, mjOBJ_JOINT, joint.c_str());
  EXPECT_GE(j, 0) << joint;
  return j < 0 ? 0 : m->jnt_qposadr[j];
}
int dof(const mjModel* m, const std::string& joint) {
  const int j = mj_name2id(m, mjOBJ_JOINT, joint.c_str());
  return j < 0 ? 0 : m->jnt_dofadr[j];
}
int actuator(const mjModel* m, const std::string& name) {
  const int a = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
  EXPECT_GE(a, 0) << name;
  return a < 0 ? 0 : a;
}
sw::Vec3<double> site(const mjModel* m, const mjData* d, const std::string& name) {
  const int s = mj_name2id(m, mjOBJ_SITE, name.c_str());
  EXPECT_GE(s, 0) << name;
  return s < 0 ? sw::Vec3<double>::Zero() : sw::Vec3<double>(d->site_xpos[3 * s], d->site_xpos[3 * s + 1], d->site_xpos[3 * s + 2]);
}

// The largest |efc_pos| of the equality rows: m for a connect, rad for a joint equality.
void equality_residual(const mjModel* m, const mjData* d, double& connect, double& joint) {
  connect = joint = 0;
  for (int i = 0; i < d->nefc; ++i) {
    if (d->efc_type[i] != mjCNSTR_EQUALITY) continue;
    double& worst = m->eq_type[d->efc_id[i]] == mjEQ_CONNECT ? connect : joint;
    worst = std::max(worst, std::abs(d->efc_pos[i]));
  }
}

struct Measured {
  double connect = 0, joint = 0;       // equality residual (m, rad)
  double rod = 0, link = 0;            // | |B - C| - l | and | |E - D| - l_R | at the sites (m)
  double guide_yaw = 0;                // the plate's yaw, which the guide holds at 0 (rad)
  double h = 0, angle = 0;             // plate pose vs direct kinematics at MuJoCo's phi (m, rad)
  double pitch = 0;                    // blade pitch vs the library's at the library's pose (rad)
  double pitch_own = 0;                // blade pitch vs the library's at MuJoCo's own pose (rad)
  double servo_tracking = 0, rotor_tracking = 0;  // MuJoCo's joints vs the commanded motion (rad)
  double binding = 0;                  // 4 servos: the least-squares pose's binding at MuJoCo's phi (m)
  // With dynamics: the servo torques of inverse_dynamics at MuJoCo's state
  // (phi, qvel, qacc of the servo hinges and the rotor) against the torque
  // the servo hinges receive from outside the mechanism in MuJoCo (actuator
  // + joint damping), and the same for the pose force J^T tau and the shaft.
  double torque = 0, torque_size = 0;  // max |d tau_i|, max |tau_i| (N m)
  double pose_force = 0, pose_force_size = 0;  // max |J^T tau_mj + Q_x| and max |Q_x| (N, N m)
  double shaft = 0, shaft_size = 0;    // max |d tau_t|, max |tau_t| (N m)
  long samples = 0;
};

void print(const char* name, int servos, const Measured& r) {
  std::printf(
      "mjcf %s (%d servos, %ld samples): equality residual %.3g m (connect), %.3g rad (joint); rod %.3g m, link "
      "%.3g m; guide yaw %.3g rad; pose vs direct kinematics %.3g m, %.3g rad; blade pitch %.3g rad (%.3g at "
      "MuJoCo's pose); binding %.3g m; tracking: servos %.3g rad, rotor %.3g rad\n",
      name, servos, r.samples, r.connect, r.joint, r.rod, r.link, r.guide_yaw, r.h, r.angle, r.pitch, r.pitch_own,
      r.binding, r.servo_tracking, r.rotor_tracking);
  if (r.pose_force_size > 0)
    std::printf("mjcf %s torques vs inverse dynamics: servos %.3g N m of %.3g (rel %.2g); J^T tau %.3g of %.3g "
                "(rel %.2g); shaft %.3g N m of %.3g (rel %.2g)\n",
                name, r.torque, r.torque_size, r.torque_size > 0 ? r.torque / r.torque_size : 0.0, r.pose_force,
                r.pose_force_size,
                r.pose_force / r.pose_force_size, r.shaft, r.shaft_size, r.shaft / r.shaft_size);
}

// The torques are compared from kSettle on: at the start of the motion the
// servos' position loops ring (phi_ddot ~ 1e4 rad/s^2 for ~10 ms), and there
// MuJoCo's soft constraints, regularised in proportion to the light rods'
// inverse mass, let the plate lag the arms: the torques then differ by about
// 2e-6 kg m^2 times phi_ddot (measured), which is MuJoCo's, not the model's.
constexpr double kSettle = 0.05;  // s

// Drive the model along the paper's motion and measure (see the top of this file).
Measured run(const sw::Params& p, const sw::MjcfOptions& opt, const sw::Scenario& sc, bool& ok,
             bool dynamics = false) {
  ok = false;
  Measured r;
  std::string xml;
  const sw::Status<double> st = sw::write_mjcf(p, opt, xml);
  EXPECT_TRUE(st.ok());
  Loaded L;
  load(xml, L);
  if (!L.m) return r;
  const mjModel* m = L.m;
  mjData* d = L.d;
  const sw::Model<double> model(p);
  const int n = model.servo_count, nb = model.rotor.blades;
  sw::Model<double> three = model;
  three.servo_count = 3;

  // Assembled at qpos0: every equality row closed to round-off.
  mj_forward(m, d);
  double c0, j0;
  equality_residual(m, d, c0, j0);
  EXPECT_LT(c0, 1e-14);
  EXPECT_LT(j0, 1e-14);
  EXPECT_NEAR(d->qpos[qpos(m, "servo1")], model.phi_ref[0], 1e-15);

  int q_servo[4], v_servo[4], a_servo[4], q_blade[8];
  for (int i = 0; i < n; ++i) {
    q_servo[i] = qpos(m, "servo" + std::to_string(i + 1));
    v_servo[i] = dof(m, "servo" + std::to_string(i + 1));
    a_servo[i] = actuator(m, "servo" + std::to_string(i + 1));
  }
  for (int k = 0; k < nb; ++k) q_blade[k] = qpos(m, "blade" + std::to_string(k + 1));
  const int q_h = qpos(m, "plate_h"), q_a = qpos(m, "plate_alpha"), q_b = qpos(m, "plate_beta"),
            q_yaw = qpos(m, "plate_yaw"), q_rotor = qpos(m, "rotor"), v_rotor = dof(m, "rotor");
  const int a_rotor = actuator(m, "rotor");

  const double t_end = sc.t_end;
  // The servos start from phi_ref (the model's qpos0); the motion from its
  // own phi(0): a smooth 0.3 s ramp between them, then 0.1 s to settle, with
  // the rotor already at speed.
  const double ramp = 0.3, settle = 0.1;
  d->qvel[v_rotor] = sc.rotor_speed;
  const double dt = m->opt.timestep;
  const long steps = long(std::llround((ramp + settle + t_end) / dt));
  const long every = std::max(1L, long(std::llround(1e-3 / dt)));  // compare every 1 ms
  sw::PlatePose<double> seed3{}, seed{};
  sw::ServoAngles<double> cmd0;
  {
    sw::MechanismState<double> s;
    sw::BladeMoments<double> l;
    sw::sample(sc, 0.0, nb, s, l);
    cmd0.phi = s.phi;
    if (n == 4) {
      sw::PlatePose<double> x;
      EXPECT_TRUE(sw::direct_kinematics(three, cmd0, x).ok());
      sw::ServoAngles<double> all;
      EXPECT_TRUE(sw::servo_angles(model, x, all).ok());
      cmd0[3] = all[3];
    }
  }
  for (long k = 0; k <= steps; ++k) {
    const double time = k * dt - ramp - settle;  // the motion's time
    sw::ServoAngles<double> cmd;
    // The rotor turns from the start of the ramp: theta_t is the motion's
    // plus rotor_speed (ramp + settle) = 2 pi.
    const double theta_t = sc.rotor_phase + sc.rotor_speed * (k * dt);
    if (time < 0) {
      const double u = std::min(1.0, (time + ramp + settle) / ramp), s = u * u * (3 - 2 * u);
      for (int i = 0; i < n; ++i) cmd[i] = model.phi_ref[i] + s * (cmd0[i] - model.phi_ref[i]);
    } else {
      sw::MechanismState<double> s;
      sw::BladeMoments<double> l;
      sw::sample(sc, time, nb, s, l);
      cmd.phi = s.phi;
      if (n == 4) {
        // The fourth servo follows the pose the three set (docs/model.md, section 6).
        sw::PlatePose<double> x;
        const bool tracked = sw::track_pose(three, cmd, seed3, x).ok();
        EXPECT_TRUE(tracked) << "t = " << time;
        if (!tracked) return r;
        seed3 = x;
        sw::ServoAngles<double> all;
        EXPECT_TRUE(sw::servo_angles(model, x, all).ok());
        cmd[3] = all[3];
      }
    }
    for (int i = 0; i < n; ++i) d->ctrl[a_servo[i]] = cmd[i];
    // The rotor's joint damping lags a position drive by damping * speed / kp: fed forward.
    d->ctrl[a_rotor] = theta_t + m->dof_damping[v_rotor] * sc.rotor_speed / m->actuator_gainprm[mjNGAIN * a_rotor];
    if (time >= 0 && k % every == 0) {
      mj_forward(m, d);
      sw::ServoAngles<double> phi;
      for (int i = 0; i < n; ++i) phi[i] = d->qpos[q_servo[i]];
      const double az = d->qpos[q_rotor];
      const sw::PlatePose<double> own{d->qpos[q_h], d->qpos[q_a], d->qpos[q_b]};
      sw::PlatePose<double> x;
      const sw::Status<double> s = sw::track_pose(model, phi, r.samples == 0 ? own : seed, x);
      EXPECT_TRUE(s.ok()) << "t = " << time;
      if (!s.ok()) return r;
      seed = x;
      sw::BladePitch<double> th, th_own;
      const bool pitched = sw::blade_pitch(model, x, az, sw::Closure::exact, th).ok() &&
                           sw::blade_pitch(model, own, az, sw::Closure::exact, th_own).ok();
      EXPECT_TRUE(pitched) << "t = " << time;
      if (!pitched) return r;
      double c, j;
      equality_residual(m, d, c, j);
      r.connect = std::max(r.connect, c);
      r.joint = std::max(r.joint, j);
      r.guide_yaw = std::max(r.guide_yaw, std::abs(d->qpos[q_yaw]));
      r.h = std::max(r.h, std::abs(own.h - x.h));
      r.angle = std::max({r.angle, std::abs(own.alpha - x.alpha), std::abs(own.beta - x.beta)});
      for (int kb = 0; kb < nb; ++kb) {
        r.pitch = std::max(r.pitch, std::abs(d->qpos[q_blade[kb]] - th[kb]));
        r.pitch_own = std::max(r.pitch_own, std::abs(d->qpos[q_blade[kb]] - th_own[kb]));
        const std::string id = std::to_string(kb + 1);
        r.link = std::max(r.link, std::abs((site(m, d, "E" + id) - site(m, d, "D" + id)).norm() - model.rotor.link));
      }
      for (int i = 0; i < n; ++i) {
        const std::string id = std::to_string(i + 1);
        r.rod = std::max(r.rod, std::abs((site(m, d, "B" + id) - site(m, d, "C" + id)).norm() - model.servo[i].rod));
        r.servo_tracking = std::max(r.servo_tracking, std::abs(phi[i] - cmd[i]));
      }
      if (n == 4) r.binding = std::max(r.binding, sw::binding(model, x, phi));
      r.rotor_tracking = std::max(r.rotor_tracking, std::abs(az - theta_t));
      if (dynamics && time >= kSettle) {
        // The library's inverse dynamics at MuJoCo's state, no blade loads (the model has none).
        sw::MechanismState<double> st;
        for (int i = 0; i < n; ++i) {
          st.phi[i] = phi[i];
          st.phi_dot[i] = d->qvel[v_servo[i]];
          st.phi_ddot[i] = d->qacc[v_servo[i]];
        }
        st.azimuth = az;
        st.azimuth_rate = d->qvel[v_rotor];
        st.azimuth_accel = d->qacc[v_rotor];
        const sw::TrackingSeed<double> ts{x, phi, x};
        sw::InverseDynamics<double> id;
        const sw::Status<double> sd = sw::inverse_dynamics(model, st, sw::BladeMoments<double>{}, sw::Closure::exact, id, &ts);
        EXPECT_TRUE(sd.ok()) << "t = " << time;
        if (!sd.ok()) return r;
        sw::ServoJacobian<double> J;
        const sw::Status<double> sj = sw::servo_jacobian(model, x, phi, J);
        EXPECT_TRUE(sj.ok()) << "t = " << time;
        sw::Vec3<double> jt = sw::Vec3<double>::Zero();
        for (int i = 0; i < n; ++i) {
          // The torque the hinge gets from outside the mechanism: its actuator and its damping.
          const double mj = d->actuator_force[a_servo[i]] + d->qfrc_passive[v_servo[i]];
          jt += J.row(i).transpose() * mj;
          if (n == 3) {
            r.torque = std::max(r.torque, std::abs(mj - id.total.tau[i]));
            r.torque_size = std::max(r.torque_size, std::abs(id.total.tau[i]));
          }
        }
        r.pose_force = std::max(r.pose_force, (jt + id.total.pose_force).cwiseAbs().maxCoeff());
        r.pose_force_size = std::max(r.pose_force_size, id.total.pose_force.cwiseAbs().maxCoeff());
        const double mj_t = d->actuator_force[a_rotor] + d->qfrc_passive[v_rotor];
        r.shaft = std::max(r.shaft, std::abs(mj_t - id.total.tau_t));
        r.shaft_size = std::max(r.shaft_size, std::abs(id.total.tau_t));
      }
      ++r.samples;
    }
    mj_step(m, d);
  }
  ok = true;
  return r;
}

sw::Params tpl(const char* name) {
  sw::Params p{sw::ParamsNoInit{}};
  EXPECT_TRUE(sw::mechanism_template(name, p));
  return p;
}

}  // namespace

TEST(Mjcf, LoadsEveryTemplateAssembled) {
  for (const sw::MechanismTemplate& t : sw::mechanism_templates()) {
    std::string xml;
    ASSERT_TRUE(sw::write_mjcf(t.build(), {}, xml).ok()) << t.name;
    Loaded L;
    load(xml, L);
    ASSERT_NE(L.m, nullptr) << t.name << ": " << L.error;
    EXPECT_EQ(L.error, "") << t.name;
    mj_forward(L.m, L.d);
    double c, j;
    equality_residual(L.m, L.d, c, j);
    EXPECT_LT(c, 1e-14) << t.name;
    EXPECT_LT(j, 1e-14) << t.name;
  }
}

TEST(Mjcf, InvalidParamsAreRefused) {
  sw::Params p;
  p.servo[0].rod = -1;
  std::string xml = "untouched";
  const sw::Status<double> s = sw::write_mjcf(p, {}, xml);
  EXPECT_EQ(s.error, sw::Error::invalid_model);
  EXPECT_EQ(xml, "untouched");
}

namespace {

// The row of docs/drawing.md's "Measured against the library" table for `name`
// (empty when there is none): "| name | servos | connect | h | angle | pitch |".
std::vector<std::string> doc_row(const std::string& name) {
  std::ifstream f(std::string(SWASHPLATE_SOURCE_DIR) + "/docs/drawing.md");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("| " + name + " |", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string c;
    while (std::getline(ss, c, '|')) {
      const std::size_t b = c.find_first_not_of(' '), e = c.find_last_not_of(' ');
      if (b != std::string::npos) cells.push_back(c.substr(b, e - b + 1));
    }
    return cells;
  }
  return {};
}

// The known case (docs/drawing.md, "Measured against the library"): on h4-90
// servo 4's rod cannot follow the paper's motion (the library stops at
// t = 0.546 s, lower_rod_unreachable, servo 4), so MuJoCo runs the paper's
// motion at half its servo amplitudes there, which every template follows.
sw::Scenario motion_of(const std::string& name) {
  sw::Scenario sc = sw::Scenario::paper();
  if (name == "h4-90")
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < sc.servo[i].count; ++k) sc.servo[i].term[k].amplitude *= 0.5;
  return sc;
}

// Every template along the paper's motion (h4-90: at half amplitude, above).
// Gates, each 10x the worst measured over the templates (MuJoCo 2.2.2, the
// default export; the template in brackets):
//   connect residual    7.2e-9 m (table1)        -> 7.2e-8 m
//   joint residual      1.2e-12 rad (h3-140)     -> 1.2e-11 rad
//   rod length error    7.2e-9 m (table1)        -> 7.2e-8 m
//   link length error   2.0e-10 m (h3-90)        -> 2e-9 m
//   pose h              6.3e-9 m (table1)        -> 6.3e-8 m
//   pose alpha, beta    1.1e-7 rad (h3-90)       -> 1.1e-6 rad
//   blade pitch         2.2e-7 rad (table1)      -> 2.2e-6 rad
//   pitch at MuJoCo's own pose 1.1e-8 rad (h3-90) -> 1.1e-7 rad
//   binding (4 servos)  1.4e-11 m (h4-45)        -> 1.4e-10 m
//   guide yaw           9.3e-13 rad (h3-90)      -> 9.3e-12 rad
//   servo tracking      2.8e-3 rad (h3-90)       -> 2.8e-2 rad (kp = 200 N m/rad, no feed-forward)
//   rotor tracking      6.1e-6 rad (table1)      -> 6.1e-5 rad
// and each template's row of the docs' table equals the measurement at its
// printed precision.
class MjcfTemplate : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(MjcfTemplate, FollowsThePaperMotion) {
  const std::string name = GetParam();
  const sw::Params p = tpl(GetParam());
  const sw::Model<double> model(p);
  long failed = -1;
  const auto all = [](const sw::SampleResult<double>&) { return true; };
  const sw::Status<double> lib = sw::run_scenario(model, sw::Scenario::paper(), sw::Closure::exact, all, &failed);
  if (name == "h4-90") {
    EXPECT_EQ(lib.error, sw::Error::lower_rod_unreachable);
    EXPECT_EQ(lib.index, 4);
    EXPECT_EQ(failed, 546);  // t = 0.546 s at the paper's 1 ms
  } else {
    ASSERT_TRUE(lib.ok()) << name << ": the library cannot run the paper's motion (sample " << failed << ")";
  }
  const sw::Scenario sc = motion_of(name);
  ASSERT_TRUE(sw::run_scenario(model, sc, sw::Closure::exact, all, &failed).ok()) << failed;
  bool ok;
  const Measured r = run(p, {}, sc, ok);
  ASSERT_TRUE(ok);
  print(GetParam(), model.servo_count, r);
  EXPECT_EQ(r.samples, 2001);
  EXPECT_LE(r.connect, 7.2e-8);
  EXPECT_LE(r.joint, 1.2e-11);
  EXPECT_LE(r.rod, 7.2e-8);
  EXPECT_LE(r.link, 2e-9);
  EXPECT_LE(r.h, 6.3e-8);
  EXPECT_LE(r.angle, 1.1e-6);
  EXPECT_LE(r.pitch, 2.2e-6);
  EXPECT_LE(r.pitch_own, 1.1e-7);
  EXPECT_LE(r.binding, 1.4e-10);
  EXPECT_LE(r.guide_yaw, 9.3e-12);
  EXPECT_LE(r.servo_tracking, 2.8e-2);
  EXPECT_LE(r.rotor_tracking, 6.1e-5);
  const std::vector<std::string> row = doc_row(name == "h4-90" ? "h4-90 (half amplitude)" : name);
  ASSERT_EQ(row.size(), 6u) << "docs/drawing.md has no row for " << name;
  EXPECT_EQ(row[1], std::to_string(model.servo_count));
  EXPECT_EQ(row[2], sw::test::figure(r.connect) + " m") << name << ": residual (connect)";
  EXPECT_EQ(row[3], sw::test::figure(r.h) + " m") << name << ": pose h";
  EXPECT_EQ(row[4], sw::test::figure(r.angle) + " rad") << name << ": pose alpha, beta";
  EXPECT_EQ(row[5], sw::test::figure(r.pitch) + " rad") << name << ": blade pitch";
}

namespace {

// Every optional mass of Table 1 switched on (the other templates carry all of
// theirs), so that no moving body but the hub (and the driver's slider) is
// a stand-in: the MJCF's bodies are the description's.
sw::Params with_every_mass(sw::Params p) {
  p.has_mass_data = true;
  for (int i = 0; i < p.servo_count; ++i) {
    sw::ServoDescription<double>& s = p.servo[i];
    if (!(s.rod_mass > 0)) s.rod_mass = 4e-3;
    if (!(s.mass > 0 && s.inertia > 0)) s.mass = 0.01, s.inertia = 2e-6, s.com = 0.5 * s.arm;
  }
  if (!(p.plate.mass > 0)) p.plate.mass = 0.04, p.plate.inertia = {8e-6, 15e-6, 8e-6};
  if (!(p.rotor.ring_mass > 0)) p.rotor.ring_mass = 0.03, p.rotor.ring_inertia = {6e-6, 11e-6, 6e-6};
  sw::BladeDescription<double>& b = p.rotor.blade;
  if (!(b.grip_mass > 0)) b.grip_mass = 0.045, b.grip_com = {0, 0, 0.03}, b.grip_inertia = {1.2e-5, 1.2e-5, 4e-6};
  if (!(b.link_mass > 0)) b.link_mass = 3e-3;
  if (!(b.blade_mass > 0)) {
    b.blade_mass = 0.12;
    b.blade_com = {0, 0, 0.25};
    b.blade_inertia = {2.5e-3, 2.5e-3, 1e-5};
  }
  return p;
}

// A body's mass, centre of mass (world) and inertia tensor about it (world
// axes) at qpos0, from MuJoCo's compiled model (principal moments and frame).
struct BodyMass {
  double mass = 0;
  sw::Vec3<double> com = sw::Vec3<double>::Zero();
  sw::Mat3<double> inertia = sw::Mat3<double>::Zero();
};
BodyMass body(const mjModel* m, const mjData* d, const std::string& name) {
  const int b = mj_name2id(m, mjOBJ_BODY, name.c_str());
  EXPECT_GE(b, 0) << name;
  BodyMass r;
  if (b < 0) return r;
  r.mass = m->body_mass[b];
  r.com = sw::Vec3<double>(d->xipos[3 * b], d->xipos[3 * b + 1], d->xipos[3 * b + 2]);
  sw::Mat3<double> R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = d->ximat[9 * b + 3 * i + j];
  const sw::Vec3<double> I(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
  r.inertia = R * I.asDiagonal() * R.transpose();
  return r;
}

// Rodrigues: v turned by angle t about the unit axis a.
sw::Vec3<double> turned(const sw::Vec3<double>& v, const sw::Vec3<double>& a, double t) {
  return std::cos(t) * v + std::sin(t) * a.cross(v) + (1 - std::cos(t)) * a.dot(v) * a;
}

// A tensor about a point moved to another at offset d from the centre of
// mass (the parallel-axis theorem).
sw::Mat3<double> shifted(const sw::Mat3<double>& I, double mass, const sw::Vec3<double>& d) {
  return I + mass * (d.squaredNorm() * sw::Mat3<double>::Identity() - d * d.transpose());
}

}  // namespace

// The MJCF's bodies against the description, every template with every mass:
// each servo arm (mass, centre of mass turned by phi_ref about the servo
// axis, moment of inertia about that axis), each pushrod and pitch link (a
// uniform bar between its balls: mass, midpoint, m l^2 / 12 across), the
// plate and the ring (mass, centre O', principal moments in the design
// frame), each grip with its blade (the sum of both bodies about the hub
// centre Q, in the grip frame R_bk at the design state) and the total mass.
// Relative 1e-12: the text carries 17 digits and MuJoCo diagonalises the
// tensors (measured: 5.1e-15 relative, the worst over every template).
TEST(Mjcf, BodiesAreTheDescription) {
  double worst = 0;
  for (const sw::MechanismTemplate& t : sw::mechanism_templates()) {
    const sw::Params p = with_every_mass(t.build());
    const sw::Model<double> model(p);
    std::string xml;
    ASSERT_TRUE(sw::write_mjcf(p, {}, xml).ok()) << t.name;
    Loaded L;
    load(xml, L);
    ASSERT_NE(L.m, nullptr) << t.name;
    mj_forward(L.m, L.d);
    sw::MechanismPoints<double> pts;
    ASSERT_TRUE(
        sw::mechanism_points(model, sw::PlatePose<double>{}, model.phi_ref, 0.0, sw::Closure::exact, pts).ok());
    auto near = [&](double got, double want, double scale, const std::string& what) {
      const double e = std::abs(got - want) / scale;
      worst = std::max(worst, e);
      EXPECT_LE(e, 1e-12) << t.name << " " << what << ": " << got << " vs " << want;
    };
    auto near3 = [&](const sw::Vec3<double>& got, const sw::Vec3<double>& want, double scale, const std::string& w) {
      for (int k = 0; k < 3; ++k) near(got[k], want[k], scale, w + "[" + std::to_string(k) + "]");
    };
    auto near33 = [&](const sw::Mat3<double>& got, const sw::Mat3<double>& want, const std::string& w) {
      const double scale = std::max(want.cwiseAbs().maxCoeff(), 1e-12);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) near(got(i, j), want(i, j), scale, w + "(" + std::to_string(i) + std::to_string(j) + ")");
    };
    const double L0 = 0.1;  // m, the scale of positions
    double total = 0;
    for (int i = 0; i < p.servo_count; ++i) {
      const sw::ServoDescription<double>& s = p.servo[i];
      const std::string id = std::to_string(i + 1);
      const sw::Vec3<double> a = s.axis.normalized();
      const BodyMass arm = body(L.m, L.d, "servo" + id + "_arm");
      near(arm.mass, s.mass, s.mass, "servo" + id + " arm mass");
      near3(arm.com, s.pivot + turned(s.com, a, model.phi_ref[i]), L0, "servo" + id + " arm CoM");
      near(a.dot(arm.inertia * a), s.inertia, s.inertia, "servo" + id + " arm inertia about its axis");
      const BodyMass rod = body(L.m, L.d, "pushrod" + id);
      const sw::Vec3<double> B = pts.servo[i].plate_ball, C = pts.servo[i].arm_ball;
      near(rod.mass, s.rod_mass, s.rod_mass, "pushrod" + id + " mass");
      near3(rod.com, (B + C) / 2, L0, "pushrod" + id + " CoM");
      const sw::Vec3<double> e = (B - C).normalized(), n = e.unitOrthogonal();
      const double bar = s.rod_mass * s.rod * s.rod / 12;
      near(n.dot(rod.inertia * n), bar, bar, "pushrod" + id + " inertia across");
      near(e.cross(n).dot(rod.inertia * e.cross(n)), bar, bar, "pushrod" + id + " inertia across");
      total += s.mass + s.rod_mass;
    }
    const sw::Vec3<double> O(0, p.plate.height, 0);
    const BodyMass plate = body(L.m, L.d, "plate"), ring = body(L.m, L.d, "ring");
    near(plate.mass, p.plate.mass, p.plate.mass, "plate mass");
    near3(plate.com, O, L0, "plate CoM");
    near33(plate.inertia, p.plate.inertia.asDiagonal(), "plate inertia");
    near(ring.mass, p.rotor.ring_mass, p.rotor.ring_mass, "ring mass");
    near3(ring.com, O, L0, "ring CoM");
    near33(ring.inertia, p.rotor.ring_inertia.asDiagonal(), "ring inertia");
    total += p.plate.mass + p.rotor.ring_mass;
    const sw::BladeDescription<double>& bd = p.rotor.blade;
    const sw::Vec3<double> Q = pts.hub_centre;
    for (int k = 0; k < p.rotor.blades; ++k) {
      const std::string id = std::to_string(k + 1);
      const sw::Mat3<double>& R = pts.blade[k].grip;
      // Each body about Q: its own tensor plus its mass at its CoM (from Q).
      const sw::Vec3<double> cg = R * bd.grip_com, cb = R * bd.blade_com;
      const sw::Mat3<double> want =
          shifted(R * sw::Mat3<double>(bd.grip_inertia.asDiagonal()) * R.transpose(), bd.grip_mass, cg) +
          shifted(R * sw::Mat3<double>(bd.blade_inertia.asDiagonal()) * R.transpose(), bd.blade_mass, cb);
      const BodyMass g = body(L.m, L.d, "grip" + id);
      near(g.mass, bd.grip_mass + bd.blade_mass, bd.grip_mass + bd.blade_mass, "grip" + id + " mass");
      near3(g.com, Q + (bd.grip_mass * cg + bd.blade_mass * cb) / (bd.grip_mass + bd.blade_mass), L0,
            "grip" + id + " CoM");
      near33(shifted(g.inertia, g.mass, g.com - Q), want, "grip" + id + " inertia about Q");
      const BodyMass link = body(L.m, L.d, "link" + id);
      const sw::Vec3<double> D = pts.blade[k].ring_ball, E = pts.blade[k].horn_ball;
      near(link.mass, bd.link_mass, bd.link_mass, "link" + id + " mass");
      near3(link.com, (D + E) / 2, L0, "link" + id + " CoM");
      const sw::Vec3<double> e = (D - E).normalized(), n = e.unitOrthogonal();
      const double bar = bd.link_mass * bd.link * bd.link / 12;
      near(n.dot(link.inertia * n), bar, bar, "link" + id + " inertia across");
      total += bd.grip_mass + bd.blade_mass + bd.link_mass;
    }
    // The stand-ins: the hub (and the driver's slider), MjcfOptions::stand_in_mass each.
    const double stand_in = sw::MjcfOptions{}.stand_in_mass;
    total += stand_in * (model.rotor.ring_yaw == sw::RingYaw::driver ? 2 : 1);
    double mj_total = 0;
    for (int b = 1; b < L.m->nbody; ++b) mj_total += L.m->body_mass[b];
    near(mj_total, total, total, "total mass");
  }
  std::printf("mjcf bodies vs the description: max rel %.2g\n", worst);
}

// MuJoCo's actuator torques along the motion against the library's inverse
// dynamics at MuJoCo's own state, every template with every mass (h4-90 at
// half amplitude): the servo torques (3 servos), the pose force J^T tau
// (every template: with 4 servos the torques' split is the actuators'
// stiffness, their J^T tau is not) and the shaft torque, from t = kSettle on.
// Gates, 10x the worst measured over the templates (MuJoCo 2.2.2), relative
// to the largest value of each along the motion:
//   servo torques  5.5e-3 (h3-90)  -> 5.5e-2
//   J^T tau        4.4e-3 (h3-90)  -> 4.4e-2
//   shaft torque   2.7e-2 (h3-120) -> 0.27 (tau_t is small: a few mN m)
TEST_P(MjcfTemplate, ActuatorsMatchInverseDynamics) {
  const std::string name = GetParam();
  // Rods and links of 40 g and 30 g: MuJoCo's constraint regularisation
  // scales with their inverse mass, and ten times the templates' masses make
  // its effect on the torques ten times smaller (measured).
  sw::Params p = with_every_mass(tpl(GetParam()));
  for (int i = 0; i < p.servo_count; ++i) p.servo[i].rod_mass = std::max(p.servo[i].rod_mass, 0.04);
  p.rotor.blade.link_mass = std::max(p.rotor.blade.link_mass, 0.03);
  sw::Scenario sc = motion_of(name);
  sc.moment_amplitude = 0;
  bool ok;
  const Measured r = run(p, {}, sc, ok, true);
  ASSERT_TRUE(ok);
  print(GetParam(), p.servo_count, r);
  EXPECT_EQ(r.samples, 2001);
  if (p.servo_count == 3) {
    EXPECT_GT(r.torque_size, 0.0);
    EXPECT_LE(r.torque, 5.5e-2 * r.torque_size);
  }
  EXPECT_GT(r.pose_force_size, 0.0);
  EXPECT_LE(r.pose_force, 4.4e-2 * r.pose_force_size);
  EXPECT_LE(r.shaft, 0.27 * r.shaft_size);
}

INSTANTIATE_TEST_SUITE_P(Templates, MjcfTemplate,
                         ::testing::Values("table1", "h3-120", "h3-135", "h3-140", "h3-90", "h4-90", "h4-45"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           std::string n = i.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// Coarser steps (swash export --timestep S; the constraints' time constant
// 2 S): the residual they leave on Table 1, measured for docs/drawing.md.
// Beyond 5e-5 s (7e-5 s, 1e-4 s) the explicit Euler step goes unstable on
// the light rods, which is why swash export refuses such steps.
TEST(Mjcf, Table1CoarserSteps) {
  const std::string doc = sw::test::read_doc("docs/drawing.md");
  std::string said = "measured on Table 1,";
  for (const double step : {2e-5, 5e-5}) {
    sw::MjcfOptions opt;
    opt.timestep = step;
    opt.constraint_time = 2 * step;
    bool ok;
    const Measured r = run(sw::Params::table1(), opt, sw::Scenario::paper(), ok);
    ASSERT_TRUE(ok) << step;
    char name[32];
    std::snprintf(name, sizeof name, "table1 timestep %g s", step);
    print(name, 3, r);
    // 10x the measured residual: 6.4e-8 m at 2e-5 s, 1.4e-6 m at 5e-5 s.
    EXPECT_LE(r.connect, step < 3e-5 ? 6.4e-7 : 1.4e-5) << step;
    said += std::string(step < 3e-5 ? " " : " and ") + sw::test::figure(r.connect) + " m at " +
            sw::test::figure(step, 1) + " s (blade pitch " +
            sw::test::figure(r.pitch) + " rad)";
  }
  EXPECT_NE(doc.find(said), std::string::npos) << "docs/drawing.md does not say: " << said;
}

// Four servos commanded inconsistently (servo 4 off by 0.02 rad): the rods
// stay rigid and the position actuators share the disagreement, so MuJoCo's
// servo angles close all four rods again (no binding at them) and the plate
// sits where the library's direct kinematics puts it for those angles.
TEST(Mjcf, H4_90InconsistentServosFight) {
  const sw::Params p = tpl("h4-90");
  const sw::Model<double> model(p);
  std::string xml;
  ASSERT_TRUE(sw::write_mjcf(p, {}, xml).ok());
  Loaded L;
  load(xml, L);
  ASSERT_NE(L.m, nullptr);
  sw::ServoAngles<double> cmd = model.phi_ref;
  const double offset = 0.02;
  const long steps = long(std::llround(0.3 / L.m->opt.timestep));
  for (long k = 0; k < steps; ++k) {
    const double u = std::min(1.0, k / (0.5 * steps));
    for (int i = 0; i < 4; ++i)
      L.d->ctrl[actuator(L.m, "servo" + std::to_string(i + 1))] = cmd[i] + (i == 3 ? u * offset : 0.0);
    mj_step(L.m, L.d);
  }
  mj_forward(L.m, L.d);
  double c, j;
  equality_residual(L.m, L.d, c, j);
  sw::ServoAngles<double> phi;
  for (int i = 0; i < 4; ++i) phi[i] = L.d->qpos[qpos(L.m, "servo" + std::to_string(i + 1))];
  sw::PlatePose<double> x;
  ASSERT_TRUE(sw::direct_kinematics(model, phi, x).ok());
  const double bind = sw::binding(model, x, phi);
  const double h = std::abs(L.d->qpos[qpos(L.m, "plate_h")] - x.h);
  const double a = std::max(std::abs(L.d->qpos[qpos(L.m, "plate_alpha")] - x.alpha),
                            std::abs(L.d->qpos[qpos(L.m, "plate_beta")] - x.beta));
  double give = 0;
  for (int i = 0; i < 4; ++i) give = std::max(give, std::abs(phi[i] - cmd[i] - (i == 3 ? offset : 0.0)));
  std::printf("mjcf h4-90 with servo 4 commanded %g rad off: equality residual %.3g m, binding at MuJoCo's phi %.3g m, "
              "pose vs direct kinematics %.3g m, %.3g rad, servos %.3g rad from their commands\n",
              offset, c, bind, h, a, give);
  // 10x the measured: residual and binding 1.2e-10 m, pose 4e-13 m and 5e-15 rad.
  EXPECT_LE(c, 1.2e-9);
  EXPECT_LE(bind, 1.2e-9);
  EXPECT_LE(h, 4e-12);
  EXPECT_LE(a, 5e-14);
  EXPECT_GT(give, 0.1 * offset);  // the actuators give way: none holds its command
  const std::string phrase = "give way by up to " + sw::test::figure(give, 1) +
                             " rad, all four rods close again (residual " + sw::test::figure(c) +
                             " m) and the plate sits where our direct kinematics puts it for MuJoCo's servo angles (" +
                             sw::test::figure(h, 1) + " m, " + sw::test::figure(a, 1) + " rad)";
  EXPECT_NE(sw::test::read_doc("docs/drawing.md").find(phrase), std::string::npos)
      << "docs/drawing.md does not say: " << phrase;
}
