// The MJCF export run by MuJoCo (io/mjcf.hpp, docs/drawing.md): the model loads,
// is assembled at qpos0, and driven along the paper's motion (the servo
// hinges by their position actuators, the rotor by its own) it agrees with
// the library's direct kinematics and blade pitch at MuJoCo's own servo
// angles and rotor azimuth. Measured: the equality constraints' residual
// (MuJoCo enforces them softly), the rods' length error at the balls' sites,
// the plate pose and the blade pitches; printed for docs/drawing.md.
//
// Built only when MuJoCo (Debian's libmujoco-dev) is found.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include "swashplate/analysis/scenario.hpp"
#include "swashplate/analysis/simulation.hpp"
#include "swashplate/core/direct_kinematics.hpp"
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
  long samples = 0;
};

void print(const char* name, int servos, const Measured& r) {
  std::printf(
      "mjcf %s (%d servos, %ld samples): equality residual %.3g m (connect), %.3g rad (joint); rod %.3g m, link "
      "%.3g m; guide yaw %.3g rad; pose vs direct kinematics %.3g m, %.3g rad; blade pitch %.3g rad (%.3g at "
      "MuJoCo's pose); binding %.3g m; tracking: servos %.3g rad, rotor %.3g rad\n",
      name, servos, r.samples, r.connect, r.joint, r.rod, r.link, r.guide_yaw, r.h, r.angle, r.pitch, r.pitch_own,
      r.binding, r.servo_tracking, r.rotor_tracking);
}

// Drive the model along the paper's motion and measure (see the top of this file).
Measured run(const sw::Params& p, const sw::MjcfOptions& opt, const sw::Scenario& sc, bool& ok) {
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

  int q_servo[4], a_servo[4], q_blade[8];
  for (int i = 0; i < n; ++i) {
    q_servo[i] = qpos(m, "servo" + std::to_string(i + 1));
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

// Every template along the paper's motion, within 1e-6: MuJoCo's equality
// residual, the rods' lengths, the plate pose against the direct kinematics
// at MuJoCo's servo angles, the blade pitches. With 4 servos every pushrod is
// kept (io/mjcf.hpp) and the fourth servo is commanded to follow the plate
// the three set; a template whose rods the library itself cannot take along
// the motion (h4-90: servo 4's rod at t = 0.546 s) is skipped.
class MjcfTemplate : public ::testing::TestWithParam<const char*> {};

TEST_P(MjcfTemplate, FollowsThePaperMotion) {
  const sw::Params p = tpl(GetParam());
  const sw::Model<double> model(p);
  const sw::Scenario sc = sw::Scenario::paper();
  long failed = -1;
  const sw::Status<double> lib = sw::run_scenario(
      model, sc, sw::Closure::exact, [](const sw::SampleResult<double>&) { return true; }, &failed);
  if (!lib) GTEST_SKIP() << GetParam() << ": the library cannot run the paper's motion (sample " << failed << ")";
  bool ok;
  const Measured r = run(p, {}, sc, ok);
  ASSERT_TRUE(ok);
  print(GetParam(), model.servo_count, r);
  EXPECT_LE(r.connect, 1e-6);
  EXPECT_LE(r.joint, 1e-6);
  EXPECT_LE(r.rod, 1e-6);
  EXPECT_LE(r.link, 1e-6);
  EXPECT_LE(r.h, 1e-6);
  EXPECT_LE(r.angle, 1e-6);
  EXPECT_LE(r.pitch, 1e-6);
  EXPECT_LE(r.pitch_own, 1e-6);
  EXPECT_LE(r.binding, 1e-6);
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
    EXPECT_LE(r.connect, step < 3e-5 ? 1e-7 : 3e-6) << step;
  }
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
  EXPECT_LE(c, 1e-6);
  EXPECT_LE(bind, 1e-6);
  EXPECT_LE(h, 1e-6);
  EXPECT_LE(a, 1e-6);
  EXPECT_GT(give, 0.1 * offset);  // the actuators give way: none holds its command
}
