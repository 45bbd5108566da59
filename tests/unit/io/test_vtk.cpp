// A written frame read back with VTK's own reader recovers the particle count and fields.
#include <doctest/doctest.h>

#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <filesystem>

#include "gransph/io/vtk_writer.hpp"

using namespace gransph;

TEST_CASE("VTK frame round trip") {
  particles::ParticleSet p;
  for (int i = 0; i < 57; ++i) {
    const Index k = p.add(Vec(0.001 * i, -0.002 * i), 1e-3 * (i + 1), 1000.0 + i, 1.5e-3, i % 2, 0, 0);
    p.v[k] = Vec(i, -i);
    p.stress[k] << -1e6 * i, 2e5, 0, 2e5, 3e5, 0, 0, 0, -4e5;
  }
  p.bodies = {{"a", 0, 57, 0, 0, 1e-3}};
  p.state = {particles::StateBlock{{"eta"}, {std::vector<double>(57, 0.84)}}};
  const auto path = (std::filesystem::temp_directory_path() / "gransph_roundtrip.vtp").string();
  io::write_vtp(path, p);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));

  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(path.c_str());
  r->Update();
  vtkPolyData* out = r->GetOutput();
  REQUIRE(out->GetNumberOfPoints() == 57);
  auto* pd = out->GetPointData();
  for (const char* name : {"velocity", "stress", "pressure", "von_mises", "density", "smoothing_length", "body_id",
                           "material_id", "internal_energy", "mass", "eta"})
    CHECK(pd->GetArray(name) != nullptr);
  CHECK(pd->GetArray("stress")->GetNumberOfComponents() == 6);
  double pt[3];
  out->GetPoint(20, pt);
  CHECK(pt[0] == doctest::Approx(0.02));
  CHECK(pt[1] == doctest::Approx(-0.04));
  CHECK(pd->GetArray("velocity")->GetComponent(20, 1) == doctest::Approx(-20.0));
  CHECK(pd->GetArray("stress")->GetComponent(20, 0) == doctest::Approx(-2e7));
  CHECK(pd->GetArray("stress")->GetComponent(20, 3) == doctest::Approx(2e5));
  CHECK(pd->GetArray("density")->GetComponent(33, 0) == doctest::Approx(1033.0));
  CHECK(pd->GetArray("pressure")->GetComponent(20, 0) == doctest::Approx((2e7 - 3e5 + 4e5) / 3));
  CHECK(pd->GetArray("eta")->GetComponent(5, 0) == doctest::Approx(0.84));
  CHECK(pd->GetArray("body_id")->GetComponent(3, 0) == 1.0);
}
