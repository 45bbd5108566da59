#include "gransph/io/vtk_writer.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "gransph/core/error.hpp"
#include "gransph/core/tensor.hpp"

namespace gransph::io {
namespace {

vtkNew<vtkDoubleArray> make_array(const char* name, int comps, Index n) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(comps);
  a->SetNumberOfTuples(n);
  return a;
}

}  // namespace

void write_vtp(const std::string& path, const particles::ParticleSet& p) {
  const Index n = p.n_real;
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(n);
  vtkNew<vtkCellArray> verts;
  for (Index i = 0; i < n; ++i) {
    double xyz[3] = {0, 0, 0};
    for (int d = 0; d < dim; ++d) xyz[d] = p.x[i][d];
    pts->SetPoint(i, xyz);
    const vtkIdType id = i;
    verts->InsertNextCell(1, &id);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->SetVerts(verts);
  auto* pd = poly->GetPointData();

  auto vel = make_array("velocity", 3, n), acc = make_array("acceleration", 3, n);
  auto sig = make_array("stress", 6, n);
  auto pres = make_array("pressure", 1, n), vm = make_array("von_mises", 1, n);
  auto rho = make_array("density", 1, n), mass = make_array("mass", 1, n);
  auto hh = make_array("smoothing_length", 1, n), ee = make_array("internal_energy", 1, n);
  vtkNew<vtkIntArray> body, mat;
  body->SetName("body_id");
  body->SetNumberOfTuples(n);
  mat->SetName("material_id");
  mat->SetNumberOfTuples(n);
  for (Index i = 0; i < n; ++i) {
    double v3[3] = {0, 0, 0}, a3[3] = {0, 0, 0};
    for (int d = 0; d < dim; ++d) {
      v3[d] = p.v[i][d];
      a3[d] = p.a[i][d];
    }
    vel->SetTuple(i, v3);
    acc->SetTuple(i, a3);
    const Mat3& s = p.stress[i];
    const double s6[6] = {s(0, 0), s(1, 1), s(2, 2), s(0, 1), s(1, 2), s(0, 2)};
    sig->SetTuple(i, s6);
    pres->SetValue(i, pressure(s));
    vm->SetValue(i, von_mises(s));
    rho->SetValue(i, p.rho[i]);
    mass->SetValue(i, p.m[i]);
    hh->SetValue(i, p.h[i]);
    ee->SetValue(i, p.e[i]);
    body->SetValue(i, p.body[i]);
    mat->SetValue(i, p.material[i]);
  }
  for (vtkDataArray* a :
       {static_cast<vtkDataArray*>(vel), static_cast<vtkDataArray*>(acc), static_cast<vtkDataArray*>(sig),
        static_cast<vtkDataArray*>(pres), static_cast<vtkDataArray*>(vm), static_cast<vtkDataArray*>(rho),
        static_cast<vtkDataArray*>(mass), static_cast<vtkDataArray*>(hh), static_cast<vtkDataArray*>(ee),
        static_cast<vtkDataArray*>(body), static_cast<vtkDataArray*>(mat)})
    pd->AddArray(a);
  pd->SetActiveVectors("velocity");
  pd->SetActiveTensors("stress");

  // Per-material state: one array per distinct field name across the bodies.
  std::map<std::string, vtkSmartPointer<vtkDoubleArray>> state;
  for (std::size_t b = 0; b < p.bodies.size() && b < p.state.size(); ++b)
    for (const auto& name : p.state[b].names)
      if (!state.count(name)) {
        auto a = vtkSmartPointer<vtkDoubleArray>::New();
        a->SetName(name.c_str());
        a->SetNumberOfTuples(n);
        a->Fill(std::numeric_limits<double>::quiet_NaN());
        state[name] = a;
      }
  for (std::size_t b = 0; b < p.bodies.size() && b < p.state.size(); ++b) {
    const auto& blk = p.state[b];
    for (std::size_t k = 0; k < blk.names.size(); ++k)
      for (Index i = p.bodies[b].begin; i < p.bodies[b].end; ++i)
        state[blk.names[k]]->SetValue(i, blk.fields[k][static_cast<std::size_t>(i - p.bodies[b].begin)]);
  }
  for (auto& [name, a] : state) pd->AddArray(a);

  // VTK encodes the frame in memory and our checked writer puts it on disk: VTK's own file
  // output crashed (SIGSEGV inside vtkXMLWriter) on a full disk instead of reporting it.
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetInputData(poly);
  w->SetDataModeToBinary();
  w->SetCompressorTypeToZLib();
  w->WriteToOutputStringOn();
  if (w->Write() != 1) throw IoError("VTK could not encode the frame " + path);
  write_atomically(path, w->GetOutputString());
}

void PvdSeries::add(double time, const std::string& relative_frame) {
  frames_.emplace_back(time, relative_frame);
  try {
    write();
  } catch (...) {
    frames_.pop_back();  // the series lists what its file lists
    throw;
  }
}

void PvdSeries::reset(std::vector<std::pair<double, std::string>> frames) {
  frames_ = std::move(frames);
  write();
}

void PvdSeries::write() const {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
  s << std::setprecision(17);
  for (const auto& [t, f] : frames_)
    s << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << f << "\"/>\n";
  s << "  </Collection>\n</VTKFile>\n";
  write_atomically(path_, s.str());
}

}  // namespace gransph::io
