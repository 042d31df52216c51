// Cost of one controller step (the per-scan hot path of the controller) and
// of one closed-loop simulation step, per robot kind.
#include <benchmark/benchmark.h>

#include <random>

#include "edgetrack/control/controller.hpp"
#include "edgetrack/data/closed_loop.hpp"

namespace ec = edgetrack::control;
namespace ed = edgetrack::data;

static void BM_ControllerStep(benchmark::State& state) {
  const auto kind = static_cast<ec::RobotKind>(state.range(0));
  ec::Controller controller(ed::robot_preset(kind).controller);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<ec::FrenetState> inputs(1024);
  for (auto& s : inputs) s = {0.0, -1.5 + 0.5 * u(rng), 0.3 * u(rng), 0.05 * u(rng)};
  std::size_t i = 0;
  ec::Command measured{};
  for (auto _ : state) {
    const auto r = controller.step(inputs[i++ & 1023], measured, 0.02);
    measured = r.command;
    benchmark::DoNotOptimize(measured);
  }
  state.SetLabel(ec::to_string(kind));
}
BENCHMARK(BM_ControllerStep)->Arg(0)->Arg(1)->Arg(2);

static void BM_ClosedLoopStraight60m(benchmark::State& state) {
  const auto model = ed::robot_preset(ec::RobotKind::FourWheelSteering);
  const auto path = ed::reference_path(ed::PathKind::Straight, ec::Side::Left, {});
  ed::ClosedLoopOptions o;
  o.y0 = -2.0;
  for (auto _ : state) {
    auto log = ed::run_closed_loop(path, model, ed::sim_config(model), o);
    benchmark::DoNotOptimize(log.data());
  }
}
BENCHMARK(BM_ClosedLoopStraight60m)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
