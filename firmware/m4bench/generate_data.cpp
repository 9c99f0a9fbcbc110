// Host side of the Cortex-M4F bench: writes the inputs of bench/ops.hpp and
// the host float core's outcome of every operation of m4bench_ops.hpp on
// each of them into one C++ source, which the M4 program (m4bench.cpp)
// links, checks its own results against and measures on.
//   m4bench_generate OUT.cpp
// Floats are written as hexadecimal literals: the M4 sees the same bits.
// Exit status 1 if an operation fails on an input (the bench would then
// time an error path, not the computation) or a value is not finite.
#include <cmath>
#include <cstdio>
#include <memory>

#include "m4bench_ops.hpp"
#include "ops.hpp"  // bench/ops.hpp: the host benchmarks' inputs
#include "swashplate/io/templates.hpp"

namespace {

static_assert(m4bench::kRing == swashplate::bench::kRing, "m4bench_ops.hpp and bench/ops.hpp disagree on the ring");

bool g_finite = true;

void put(std::FILE* f, float v) {
  if (!std::isfinite(v)) {
    g_finite = false;
    v = 0.0f;
  }
  std::fprintf(f, "%af,", double(v));
}

template <int N>
void put_array(std::FILE* f, const float (&a)[m4bench::kRing][N]) {
  std::fprintf(f, "{");
  for (int k = 0; k < m4bench::kRing; ++k) {
    std::fprintf(f, "{");
    for (int i = 0; i < N; ++i) put(f, a[k][i]);
    std::fprintf(f, "},\n");
  }
  std::fprintf(f, "},\n");
}

void put_array(std::FILE* f, const float (&a)[m4bench::kRing]) {
  std::fprintf(f, "{");
  for (int k = 0; k < m4bench::kRing; ++k) put(f, a[k]);
  std::fprintf(f, "},\n");
}

// The templates' descriptions as code (doubles, exact): template_params.
void put_vec(std::FILE* f, const char* name, const swashplate::Vec3<double>& v) {
  std::fprintf(f, "  %s = swashplate::Vec3<double>(%a, %a, %a);\n", name, v[0], v[1], v[2]);
}
void put_params(std::FILE* f, int t, const swashplate::Params& p) {
  std::fprintf(f, "  if (t == %d) {\n  p.gravity = %a;\n", t, p.gravity);
  std::fprintf(f, "  p.plate.height = %a;\n  p.plate.guide_azimuth = %a;\n  p.plate.mass = %a;\n", p.plate.height,
               p.plate.guide_azimuth, p.plate.mass);
  put_vec(f, "p.plate.inertia", p.plate.inertia);
  std::fprintf(f, "  p.servo_count = %d;\n", p.servo_count);
  for (int i = 0; i < swashplate::kMaxServos; ++i) {
    const swashplate::ServoDescription<double>& d = p.servo[i];
    char n[64];
    std::snprintf(n, sizeof n, "p.servo[%d].", i);
    std::string b(n);
    put_vec(f, (b + "pivot").c_str(), d.pivot);
    put_vec(f, (b + "axis").c_str(), d.axis);
    put_vec(f, (b + "arm").c_str(), d.arm);
    put_vec(f, (b + "ball").c_str(), d.ball);
    put_vec(f, (b + "com").c_str(), d.com);
    std::fprintf(f, "  %srod = %a; %stravel_min = %a; %stravel_max = %a;\n", n, d.rod, n, d.travel_min, n, d.travel_max);
    std::fprintf(f, "  %smass = %a; %sinertia = %a; %srod_mass = %a;\n", n, d.mass, n, d.inertia, n, d.rod_mass);
  }
  const swashplate::RotorDescription<double>& r = p.rotor;
  std::fprintf(f, "  p.rotor.blades = %d;\n  p.rotor.hub_height = %a;\n  p.rotor.ring_yaw = swashplate::RingYaw(%d);\n",
               r.blades, r.hub_height, int(r.ring_yaw));
  std::fprintf(f, "  p.rotor.rotation = swashplate::Rotation(%d);\n", int(r.rotation));
  std::fprintf(f, "  p.rotor.driver_azimuth = %a;\n  p.rotor.ring_mass = %a;\n", r.driver_azimuth, r.ring_mass);
  put_vec(f, "p.rotor.ring_inertia", r.ring_inertia);
  const swashplate::BladeDescription<double>& bl = r.blade;
  put_vec(f, "p.rotor.blade.feathering_axis", bl.feathering_axis);
  put_vec(f, "p.rotor.blade.horn", bl.horn);
  put_vec(f, "p.rotor.blade.ring_ball", bl.ring_ball);
  put_vec(f, "p.rotor.blade.grip_com", bl.grip_com);
  put_vec(f, "p.rotor.blade.grip_inertia", bl.grip_inertia);
  put_vec(f, "p.rotor.blade.blade_com", bl.blade_com);
  put_vec(f, "p.rotor.blade.blade_inertia", bl.blade_inertia);
  std::fprintf(f, "  p.rotor.blade.link = %a;\n  p.rotor.blade.link_mass = %a;\n  p.rotor.blade.grip_mass = %a;\n",
               bl.link, bl.link_mass, bl.grip_mass);
  std::fprintf(f, "  p.rotor.blade.blade_mass = %a;\n  p.has_mass_data = %s;\n  }\n", bl.blade_mass,
               p.has_mass_data ? "true" : "false");
}
}  // namespace

int main(int argc, char** argv) {
  using namespace m4bench;
  if (argc != 2) {
    std::fprintf(stderr, "usage: m4bench_generate OUT.cpp\n");
    return 2;
  }
  // The host benchmarks' inputs, flattened.
  static const swashplate::bench::Inputs<float> host;
  static Inputs in;
  for (int k = 0; k < kRing; ++k) {
    in.cmd[k][0] = host.cmd[k].collective, in.cmd[k][1] = host.cmd[k].az0, in.cmd[k][2] = host.cmd[k].az90;
    in.pose[k][0] = host.pose[k].h, in.pose[k][1] = host.pose[k].alpha, in.pose[k][2] = host.pose[k].beta;
    in.prev_pose[k][0] = host.seed[k].pose.h, in.prev_pose[k][1] = host.seed[k].pose.alpha;
    in.prev_pose[k][2] = host.seed[k].pose.beta;
    for (int i = 0; i < 3; ++i) in.phi[k][i] = host.phi[k][i], in.prev_phi[k][i] = host.seed[k].phi[i];
    in.azimuth[k] = host.azimuth[k];
    for (int i = 0; i < 3; ++i) {
      in.q[k][i] = host.state[k].phi[i];
      in.qd[k][i] = host.state[k].phi_dot[i];
      in.qdd[k][i] = host.state[k].phi_ddot[i];
    }
    in.q[k][3] = host.state[k].azimuth, in.qd[k][3] = host.state[k].azimuth_rate;
    in.qdd[k][3] = host.state[k].azimuth_accel;
    in.loads[k][0] = host.loads[k][0], in.loads[k][1] = host.loads[k][1];
  }
  const auto ctx = std::make_unique<Context>(in);
  if (ctx->init_status != 0) {
    std::fprintf(stderr, "m4bench_generate: swp_init or linearize failed (status %d)\n", ctx->init_status);
    return 1;
  }
  // The templates: their descriptions and bench/ops.hpp's inputs on each.
  static TemplateInputs tin[kTemplates];
  swashplate::Params tparams[kTemplates];
  for (int t = 0; t < kTemplates; ++t) {
    if (!swashplate::mechanism_template(kTemplateNames[t], tparams[t])) {
      std::fprintf(stderr, "m4bench_generate: no template %s\n", kTemplateNames[t]);
      return 1;
    }
    const auto h = std::make_unique<swashplate::bench::Inputs<float>>(tparams[t], false);
    TemplateInputs& ti = tin[t];
    for (int k = 0; k < kRing; ++k) {
      ti.cmd[k][0] = h->cmd[k].collective, ti.cmd[k][1] = h->cmd[k].az0, ti.cmd[k][2] = h->cmd[k].az90;
      ti.prev_pose[k][0] = h->seed[k].pose.h, ti.prev_pose[k][1] = h->seed[k].pose.alpha;
      ti.prev_pose[k][2] = h->seed[k].pose.beta;
      for (int i = 0; i < 4; ++i) {
        ti.phi[k][i] = h->phi[k][i];
        ti.prev_phi[k][i] = h->seed[k].phi[i];
        ti.q[k][i] = h->state[k].phi[i];
        ti.qd[k][i] = h->state[k].phi_dot[i];
        ti.qdd[k][i] = h->state[k].phi_ddot[i];
        ti.loads[k][i] = h->loads[k][i];
      }
      ti.q[k][4] = h->state[k].azimuth, ti.qd[k][4] = h->state[k].azimuth_rate;
      ti.qdd[k][4] = h->state[k].azimuth_accel;
    }
  }
  std::unique_ptr<TemplateContext> tctx[kTemplates];
  for (int t = 0; t < kTemplates; ++t) {
    tctx[t] = std::make_unique<TemplateContext>(tin[t], tparams[t]);
    if (tctx[t]->init_status != 0) {
      std::fprintf(stderr, "m4bench_generate: %s: swp_init failed (status %d)\n", kTemplateNames[t],
                   tctx[t]->init_status);
      return 1;
    }
    g_templates[t] = tctx[t].get();
  }

  std::FILE* f = std::fopen(argv[1], "w");
  if (!f) {
    std::fprintf(stderr, "m4bench_generate: cannot write %s\n", argv[1]);
    return 1;
  }
  std::fprintf(f,
               "// Generated by m4bench_generate (firmware/m4bench/generate_data.cpp): the inputs of\n"
               "// bench/ops.hpp and the host float core's outcome of each operation. Do not edit.\n"
               "#include \"m4bench_ops.hpp\"\n\n"
               "namespace m4bench {\n\n"
               "const Inputs kInputs = {\n");
  put_array(f, in.cmd);
  put_array(f, in.pose);
  put_array(f, in.phi);
  put_array(f, in.azimuth);
  put_array(f, in.q);
  put_array(f, in.qd);
  put_array(f, in.qdd);
  put_array(f, in.loads);
  put_array(f, in.prev_pose);
  put_array(f, in.prev_phi);
  std::fprintf(f, "};\n\nconst TemplateInputs kTemplateInputs[kTemplates] = {\n");
  for (int t = 0; t < kTemplates; ++t) {
    std::fprintf(f, "{\n");
    put_array(f, tin[t].cmd);
    put_array(f, tin[t].phi);
    put_array(f, tin[t].prev_pose);
    put_array(f, tin[t].prev_phi);
    put_array(f, tin[t].q);
    put_array(f, tin[t].qd);
    put_array(f, tin[t].qdd);
    put_array(f, tin[t].loads);
    std::fprintf(f, "},\n");
  }
  std::fprintf(f, "};\n\nvoid template_params(int t, swashplate::Params& p) {\n");
  for (int t = 0; t < kTemplates; ++t) put_params(f, t, tparams[t]);
  std::fprintf(f, "}\n\n");
  std::fprintf(f, "const Outcome kExpected[kOperationCount][kRing] = {\n");

  int failed = 0;
  auto write_op = [&](const char* name, float (*run)(const Context&, int, Outcome&)) {
    int failures = 0;
    std::fprintf(f, "// %s\n{", name);
    for (int k = 0; k < kRing; ++k) {
      Outcome o{};
      run(*ctx, k, o);
      if (o.status != 0) ++failures;
      std::fprintf(f, "{%d,%d,{", o.status, o.count);
      for (int i = 0; i < kMaxOutputs; ++i) put(f, o.v[i]);
      std::fprintf(f, "}},\n");
    }
    std::fprintf(f, "},\n");
    if (failures) {
      std::fprintf(stderr, "m4bench_generate: %s fails on %d of %d inputs\n", name, failures, kRing);
      ++failed;
    }
  };
#define M4BENCH_WRITE(name) write_op(#name, &op::name<true>);
  M4BENCH_OPERATIONS(M4BENCH_WRITE)
#undef M4BENCH_WRITE
  std::fprintf(f, "};\n\n}  // namespace m4bench\n");
  if (std::fclose(f) != 0) {
    std::fprintf(stderr, "m4bench_generate: error writing %s\n", argv[1]);
    return 1;
  }
  if (!g_finite) {
    std::fprintf(stderr, "m4bench_generate: a non-finite input or result\n");
    return 1;
  }
  return failed ? 1 : 0;
}
