// Benchmark (not a test): updates per second of each material law, elastic and plastic steps
// apart, along a fixed path. Prints what it measured; never fails on time.
#include <chrono>
#include <cstdio>
#include <string>

#include "../unit/case_text.hpp"
#include "gransph/io/case_file.hpp"

using namespace gransph;

namespace {

template <class Law>
void bench(const std::string& name, const Law& law, typename Law::State s, const Mat3& D_plastic, const Mat3& D_elastic,
           double dt, int n) {
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  int plastic = 0;
  for (int k = 0; k < n; ++k) {
    const auto next = law.update(s, D_plastic, Mat3::Zero(), dt).state;
    if constexpr (requires { next.active; })
      plastic += next.active != 0;
    else if constexpr (requires { next.plastic_strain; })
      plastic += next.plastic_strain > s.plastic_strain;
    s = next;
  }
  const double tp = std::chrono::duration<double>(clock::now() - t0).count();
  t0 = clock::now();
  // Elastic steps: a tiny unloading increment from the loaded state.
  for (int k = 0; k < n; ++k) {
    const auto next = law.update(s, D_elastic, Mat3::Zero(), dt * 1e-6).state;
    s = next;
  }
  const double te = std::chrono::duration<double>(clock::now() - t0).count();
  std::printf("%-22s plastic path: %.3e updates/s (%d of %d steps plastic); elastic steps: %.3e updates/s\n",
              name.c_str(), n / tp, plastic, n, n / te);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string src = argc > 1 ? argv[1] : ".";
  auto material = [&](const std::string& file) {
    const std::string text =
        "[simulation]\nend_time = 1e-6\ncfl = 0.3\n[sph]\nkernel = \"cubic_spline\"\nh_over_dx = 1.5\n"
        "[[materials]]\nname = \"m\"\nfile = \"" +
        src + "/cases/materials/" + file +
        "\"\n"
        "[[bodies]]\nname = \"b\"\nmaterial = \"m\"\ndx = 1e-3\n"
        "geometry = { shape = \"disc\", center = [0.0, 0.0], radius = 0.005 }\n";
    return testing::read_case_text("bench_laws.toml", text).materials[0].law;
  };
  Mat3 Dc = Mat3::Zero(), De = Mat3::Zero();
  Dc(0, 0) = -1e5;  // uniaxial-strain compression, 1/s
  De(0, 0) = 1e2;
  const materials::Elastic steel({7850.0, 200e9, 0.3});
  bench("elastic", steel, {}, Dc, De, 1e-9, 200000);
  const auto cu = std::get<materials::ZerilliArmstrong>(material("copper.toml"));
  bench("zerilli_armstrong", cu, cu.initial_state(), Dc, De, 1e-8, 200000);
  const auto ag = std::get<materials::AnandGu>(material("al2o3_text_mu_cv.toml"));
  Mat3 Dg = Mat3::Zero();
  Dg(0, 0) = -1e6;
  bench("anand_gu (compaction)", ag, ag.initial_state(), Dg, De, 1e-9, 5000);
  return 0;
}
