#include "silo/app/particle_vtk_writer.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeUInt64Array.h>
#include <vtkXMLPolyDataWriter.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace silo::app {

namespace fs = std::filesystem;

namespace {

void check_length(const char* name, std::size_t length, std::size_t spheres) {
  if (length != spheres)
    throw std::invalid_argument(std::string("particle snapshot: ") + name + " has " + std::to_string(length) +
                                " entries, position_m has " + std::to_string(spheres));
}

// The shortest text that reads back to the same double: the .pvd times are exactly the
// snapshot times.
std::string to_text(double value) {
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, r.ptr);
}

void rename_into_place(const fs::path& partial, const fs::path& file) {
  std::error_code ec;
  fs::rename(partial, file, ec);
  if (ec)
    throw std::runtime_error("cannot rename " + partial.string() + " to " + file.string() + ": " +
                             ec.message());
}

vtkNew<vtkDoubleArray> double_array(const char* name, int components, std::size_t tuples) {
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(static_cast<vtkIdType>(tuples));
  return array;
}

// The byte order of this machine, as the VTK XML formats spell it.
const char* byte_order() {
  const std::uint16_t one = 1;
  unsigned char first_byte = 0;
  std::memcpy(&first_byte, &one, 1);
  return first_byte == 1 ? "LittleEndian" : "BigEndian";
}

}  // namespace

ParticleVtkWriter::ParticleVtkWriter(fs::path directory, std::string basename)
    : directory_(std::move(directory)), basename_(std::move(basename)) {
  // The name ends up in file names and, unescaped, in the XML of the .pvd.
  bool plain = !basename_.empty();
  for (const char c : basename_) {
    const bool allowed = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                         c == '_' || c == '-' || c == '.';
    plain = plain && allowed;
  }
  if (!plain)
    throw std::invalid_argument("particle file name '" + basename_ +
                                "': use letters, digits, '_', '-' and '.' only");
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec) throw std::runtime_error("cannot create folder " + directory_.string() + ": " + ec.message());
}

fs::path ParticleVtkWriter::collection_file() const { return directory_ / (basename_ + ".pvd"); }

void ParticleVtkWriter::write(const ParticleSnapshot& snapshot) {
  const std::size_t n = snapshot.position_m.size();
  check_length("radius_m", snapshot.radius_m.size(), n);
  check_length("velocity_m_s", snapshot.velocity_m_s.size(), n);
  check_length("body_id", snapshot.body_id.size(), n);
  check_length("material", snapshot.material.size(), n);
  if (!std::isfinite(snapshot.time_s)) throw std::invalid_argument("particle snapshot: time_s is not finite");
  // ParaView orders the data sets of a collection by time; equal times would hide a snapshot.
  if (!entries_.empty() && !(snapshot.time_s > entries_.back().time_s))
    throw std::invalid_argument("particle snapshot at time_s = " + to_text(snapshot.time_s) +
                                " is not later than the previous one at " + to_text(entries_.back().time_s));

  // One point per sphere centre and one vertex cell per point: ParaView shows (and the Glyph
  // filter places glyphs at) points only where cells reference them.
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  vtkNew<vtkCellArray> vertices;
  vertices->AllocateExact(static_cast<vtkIdType>(n), static_cast<vtkIdType>(n));

  auto radius = double_array("radius_m", 1, n);
  auto diameter = double_array("diameter_m", 1, n);  // for the Glyph filter's unit sphere
  auto velocity = double_array("velocity_m_s", 3, n);
  auto speed = double_array("speed_m_s", 1, n);
  vtkNew<vtkTypeUInt64Array> body_id;
  body_id->SetName("body_id");
  body_id->SetNumberOfValues(static_cast<vtkIdType>(n));
  vtkNew<vtkIntArray> material;
  material->SetName("material");
  material->SetNumberOfValues(static_cast<vtkIdType>(n));

  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<vtkIdType>(i);
    const std::array<double, 3>& x = snapshot.position_m[i];
    const std::array<double, 3>& v = snapshot.velocity_m_s[i];
    points->SetPoint(id, x[0], x[1], x[2]);
    vertices->InsertNextCell(1, &id);
    radius->SetValue(id, snapshot.radius_m[i]);
    diameter->SetValue(id, 2.0 * snapshot.radius_m[i]);
    velocity->SetTypedTuple(id, v.data());
    speed->SetValue(id, std::hypot(v[0], v[1], v[2]));
    body_id->SetValue(id, snapshot.body_id[i]);
    material->SetValue(id, snapshot.material[i]);
  }

  vtkNew<vtkPolyData> poly_data;
  poly_data->SetPoints(points);
  poly_data->SetVerts(vertices);
  vtkPointData* point_data = poly_data->GetPointData();
  point_data->AddArray(radius);
  point_data->AddArray(diameter);
  point_data->AddArray(velocity);
  point_data->AddArray(speed);
  point_data->AddArray(body_id);
  point_data->AddArray(material);
  point_data->SetActiveScalars("diameter_m");
  point_data->SetActiveVectors("velocity_m_s");
  // ParaView reads the time of a lone .vtp (opened without the .pvd) from "TimeValue".
  vtkNew<vtkDoubleArray> time_value;
  time_value->SetName("TimeValue");
  time_value->SetNumberOfValues(1);
  time_value->SetValue(0, snapshot.time_s);
  poly_data->GetFieldData()->AddArray(time_value);

  char index[32];
  std::snprintf(index, sizeof index, "%06zu", entries_.size());
  const std::string name = basename_ + "_" + index + ".vtp";
  const fs::path file = directory_ / name;
  fs::path partial = file;
  partial += ".partial";

  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(partial.string().c_str());
  writer->SetInputData(poly_data);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();    // raw binary, not base64: smaller and faster
  writer->SetCompressorTypeToZLib();  // VTK bundles zlib, so it is always there
  writer->SetHeaderTypeToUInt64();    // block sizes beyond 4 GiB for very large snapshots
  // VTK reports the cause on stderr itself; its error codes live in a module we do not link.
  if (writer->Write() != 1 || writer->GetErrorCode() != 0)
    throw std::runtime_error("cannot write particle snapshot " + partial.string() + " (VTK error code " +
                             std::to_string(writer->GetErrorCode()) + ")");
  rename_into_place(partial, file);

  entries_.push_back({snapshot.time_s, name});
  try {
    write_collection();
  } catch (...) {
    entries_.pop_back();  // the next snapshot takes this index again and overwrites the file
    throw;
  }
}

void ParticleVtkWriter::write_collection() const {
  std::string xml =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
      "byte_order=\"";
  xml += byte_order();
  xml += "\">\n  <Collection>\n";
  for (const Entry& entry : entries_)
    xml += "    <DataSet timestep=\"" + to_text(entry.time_s) + "\" group=\"\" part=\"0\" file=\"" +
           entry.file + "\"/>\n";
  xml += "  </Collection>\n</VTKFile>\n";

  const fs::path file = collection_file();
  fs::path partial = file;
  partial += ".partial";
  {
    std::ofstream out(partial, std::ios::out | std::ios::trunc | std::ios::binary);
    out.write(xml.data(), static_cast<std::streamsize>(xml.size()));
    out.close();
    if (!out) throw std::runtime_error("cannot write " + partial.string());
  }
  rename_into_place(partial, file);
}

void ParticleVtkWriter::resume_after(std::vector<Entry> entries) {
  if (!entries_.empty()) throw std::logic_error("ParticleVtkWriter::resume_after: snapshots already written");
  entries_ = std::move(entries);
}

}  // namespace silo::app
