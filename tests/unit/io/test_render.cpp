// PNG pictures: a rendered frame has the expected size, the colour map at the particles, and
// the background elsewhere.
#include <doctest/doctest.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <filesystem>

#include "gransph/io/render.hpp"

using namespace gransph;

TEST_CASE("viridis end points") {
  const auto a = io::viridis(0.0), b = io::viridis(1.0), c = io::viridis(7.0);
  CHECK(int(a[0]) == 68);   // 0.267 * 255
  CHECK(int(b[1]) == 231);  // 0.906 * 255
  CHECK(c == b);            // clamped
}

TEST_CASE("render_png draws particles in their colours on a white background") {
  io::RenderPoints pts;
  for (int i = 0; i < 10; ++i) {
    pts.x.emplace_back(0.01 * i, 0.0);
    pts.radius.push_back(0.004);
    pts.value.push_back(i < 5 ? 0.0 : 1.0);
  }
  const auto path = (std::filesystem::temp_directory_path() / "gransph_render_test.png").string();
  io::RenderOptions o;
  o.width = 600;
  const auto [lo, hi] = io::render_png(pts, o, path);
  CHECK(lo == 0.0);
  CHECK(hi == 1.0);
  vtkNew<vtkPNGReader> r;
  r->SetFileName(path.c_str());
  r->Update();
  int d[3];
  r->GetOutput()->GetDimensions(d);
  CHECK(d[0] == 600);
  // Plot width 600 - 110 - 40 = 450 px over 0.098 m: the first particle's centre, row mid-height.
  const double scale = 450 / 0.098;
  const int x0 = static_cast<int>(20 + 0.004 * scale), y = d[1] / 2;
  auto px = [&](int x) {
    auto* p = static_cast<unsigned char*>(r->GetOutput()->GetScalarPointer(x, y, 0));
    return std::array<unsigned char, 3>{p[0], p[1], p[2]};
  };
  CHECK(px(x0) == io::viridis(0.0));
  CHECK(px(static_cast<int>(20 + (0.004 + 0.09) * scale)) == io::viridis(1.0));
  // Between the data and the colour bar: background.
  const std::array<unsigned char, 3> white{255, 255, 255};
  CHECK(px(20 + 450 + 5) == white);
}
