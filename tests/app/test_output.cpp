// The output files of a run: the output folder, CSV time series, manifest.json and the particle
// snapshots for ParaView. Every test works in a fresh folder under the system temp folder.
#include "silo/app/csv_writer.hpp"
#include "silo/app/manifest.hpp"
#include "silo/app/output_directory.hpp"
#include "silo/app/particle_vtk_writer.hpp"
#include "silo/app/version.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <vtkAOSDataArrayTemplate.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using silo::app::CsvWriter;
using silo::app::OutputDirectoryError;
using silo::app::ParticleSnapshot;
using silo::app::ParticleVtkWriter;
using silo::app::prepare_output_directory;
using silo::app::RunManifest;

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

std::vector<std::string> read_lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = line.find(separator, begin);
    fields.push_back(line.substr(begin, end == std::string::npos ? end : end - begin));
    if (end == std::string::npos) return fields;
    begin = end + 1;
  }
}

double parse_double(const std::string& text) {
  double value = 0;
  const std::from_chars_result r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size())
    throw std::runtime_error("not a number: '" + text + "'");
  return value;
}

// A fresh folder per test, removed afterwards.
class OutputTest : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device random;
    dir_ = fs::temp_directory_path() /
           ("silo_test_output_" + std::string(info->name()) + "_" + std::to_string(random()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

// ---------------------------------------------------------------------------------------------
// prepare_output_directory
// ---------------------------------------------------------------------------------------------

using OutputDirectoryTest = OutputTest;

TEST_F(OutputDirectoryTest, CreatesNestedParents) {
  const fs::path out = dir_ / "runs" / "2026" / "case_a";
  prepare_output_directory(out, false);
  EXPECT_TRUE(fs::is_directory(out));
  // An existing empty folder is fine, with or without --force.
  EXPECT_NO_THROW(prepare_output_directory(out, false));
  EXPECT_NO_THROW(prepare_output_directory(out, true));
}

TEST_F(OutputDirectoryTest, RefusesNonEmptyFolderWithoutForce) {
  const fs::path out = dir_ / "run";
  fs::create_directories(out);
  write_text(out / "mass.csv", "old results\n");
  try {
    prepare_output_directory(out, false);
    FAIL() << "a non-empty folder was accepted without --force";
  } catch (const OutputDirectoryError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(out.string()), std::string::npos) << message;
    EXPECT_NE(message.find("not empty"), std::string::npos) << message;
    EXPECT_NE(message.find("--force"), std::string::npos) << message;
  }
  EXPECT_EQ(read_text(out / "mass.csv"), "old results\n");
}

TEST_F(OutputDirectoryTest, ForceAcceptsNonEmptyFolderAndDeletesNothing) {
  const fs::path out = dir_ / "run";
  fs::create_directories(out / "particles");
  write_text(out / "notes.txt", "keep me\n");
  write_text(out / "particles" / "particles_000000.vtp", "old snapshot\n");
  EXPECT_NO_THROW(prepare_output_directory(out, true));
  EXPECT_EQ(read_text(out / "notes.txt"), "keep me\n");
  EXPECT_EQ(read_text(out / "particles" / "particles_000000.vtp"), "old snapshot\n");
}

TEST_F(OutputDirectoryTest, RefusesAPathThatIsAFile) {
  const fs::path file = dir_ / "results";
  write_text(file, "a file, not a folder\n");
  for (const bool force : {false, true}) {
    try {
      prepare_output_directory(file, force);
      FAIL() << "a file was accepted as output folder (force = " << force << ")";
    } catch (const OutputDirectoryError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(file.string()), std::string::npos) << message;
      EXPECT_NE(message.find("not a folder"), std::string::npos) << message;
    }
  }
  EXPECT_EQ(read_text(file), "a file, not a folder\n");
  // A folder below a file cannot be created either, and says so as an OutputDirectoryError.
  EXPECT_THROW(prepare_output_directory(file / "sub", false), OutputDirectoryError);
}

// ---------------------------------------------------------------------------------------------
// CsvWriter
// ---------------------------------------------------------------------------------------------

using CsvWriterTest = OutputTest;

TEST_F(CsvWriterTest, HeaderWithUnitsIsFirstNonCommentLine) {
  const fs::path file = dir_ / "discharge.csv";
  {
    CsvWriter csv(file, {"time_s", "mass_kg", "flow_rate_kg_s"},
                  {"case: soy12_d40_reduced", "mass_kg: beans in the silo\nflow_rate_kg_s: outflow"});
    csv.add_row({0.0, 1.5, 0.0});
    csv.close();
  }
  const std::vector<std::string> lines = read_lines(file);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "# case: soy12_d40_reduced");
  EXPECT_EQ(lines[1], "# mass_kg: beans in the silo");
  EXPECT_EQ(lines[2], "# flow_rate_kg_s: outflow");
  std::size_t first = 0;
  while (first < lines.size() && lines[first].rfind('#', 0) == 0) ++first;
  ASSERT_LT(first, lines.size());
  EXPECT_EQ(lines[first], "time_s,mass_kg,flow_rate_kg_s");
  EXPECT_EQ(lines[first + 1], "0,1.5,0");
}

TEST_F(CsvWriterTest, ValuesRoundTripExactlyThroughText) {
  const std::vector<double> values = {0.1,
                                      1.0 / 3.0,
                                      std::acos(-1.0),
                                      -2.5e-7,
                                      6.02214076e23,
                                      1e22,
                                      123456789012345678.0,
                                      std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::min(),
                                      std::numeric_limits<double>::denorm_min(),
                                      std::numeric_limits<double>::epsilon(),
                                      std::nextafter(1.0, 2.0),
                                      -0.0,
                                      std::numeric_limits<double>::infinity()};
  const fs::path file = dir_ / "values.csv";
  {
    CsvWriter csv(file, {"value_1", "twice_1"});
    for (const double v : values) csv.add_row(std::vector<double>{v, 2 * v});
    csv.close();
    EXPECT_EQ(csv.rows_written(), values.size());
  }
  const std::vector<std::string> lines = read_lines(file);
  ASSERT_EQ(lines.size(), values.size() + 1);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::vector<std::string> fields = split(lines[i + 1], ',');
    ASSERT_EQ(fields.size(), 2u) << lines[i + 1];
    EXPECT_EQ(parse_double(fields[0]), values[i]) << fields[0];
    EXPECT_EQ(parse_double(fields[1]), 2 * values[i]) << fields[1];
    EXPECT_EQ(std::signbit(parse_double(fields[0])), std::signbit(values[i])) << fields[0];
  }
}

TEST_F(CsvWriterTest, WrongColumnCountThrows) {
  const fs::path file = dir_ / "series.csv";
  CsvWriter csv(file, {"time_s", "mass_kg", "flow_rate_kg_s"});
  EXPECT_THROW(csv.add_row({1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(csv.add_row({1.0, 2.0, 3.0, 4.0}), std::invalid_argument);
  EXPECT_THROW(csv.add_row(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(csv.add_row(std::vector<double>{1.0, 2.0}), std::invalid_argument);
  csv.add_row({1.0, 2.0, 3.0});
  csv.close();
  EXPECT_EQ(csv.rows_written(), 1u);
  // The refused rows left nothing behind in the file.
  const std::vector<std::string> lines = read_lines(file);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], "1,2,3");
  EXPECT_THROW(csv.add_row({1.0, 2.0, 3.0}), std::logic_error);  // closed
}

TEST_F(CsvWriterTest, ColumnNameWithoutUnitSuffixThrows) {
  const fs::path file = dir_ / "series.csv";
  const std::vector<std::vector<std::string>> bad_headers = {{"time_s", "mass"},  // no unit
                                                             {"_s"},              // a unit without a quantity
                                                             {"time_"},           // a '_' without a unit
                                                             {""},                //
                                                             {"mass kg"},         // whitespace
                                                             {"mass,total_kg"},   // would split the header
                                                             {"time_s", "time_s"},  // twice the same column
                                                             {}};                   // no column at all
  for (const auto& header : bad_headers) {
    EXPECT_THROW(CsvWriter(file, header), std::invalid_argument)
        << (header.empty() ? std::string("(none)") : header.back());
  }
  // Refused before anything was opened.
  EXPECT_FALSE(fs::exists(file.string() + ".partial"));
  EXPECT_FALSE(fs::exists(file));
  EXPECT_NO_THROW(
      CsvWriter(dir_ / "ok.csv", {"time_s", "porosity_1", "contacts_count", "torque_N_m", "flow_rate_kg_s"}));
}

TEST_F(CsvWriterTest, PartialFileExistsBeforeCloseAndIsRenamedAfter) {
  const fs::path file = dir_ / "series.csv";
  write_text(file, "results of an older run\n");  // as with --force
  const fs::path partial = file.string() + ".partial";
  CsvWriter csv(file, {"time_s", "mass_kg"});
  EXPECT_EQ(csv.file(), file);
  EXPECT_EQ(csv.partial_file(), partial);
  csv.add_row({0.25, 3.0});
  csv.flush();
  EXPECT_TRUE(fs::exists(partial));
  EXPECT_EQ(read_text(partial), "time_s,mass_kg\n0.25,3\n");  // flushed rows are on disk
  EXPECT_EQ(read_text(file), "results of an older run\n");    // not yet replaced
  csv.close();
  EXPECT_FALSE(csv.is_open());
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_EQ(read_text(file), "time_s,mass_kg\n0.25,3\n");
  EXPECT_NO_THROW(csv.close());  // a second close does nothing
}

TEST_F(CsvWriterTest, DestructorClosesAndRenames) {
  const fs::path file = dir_ / "series.csv";
  {
    CsvWriter csv(file, {"time_s"});
    csv.add_row({1.0});
    CsvWriter moved = std::move(csv);  // the moved-to writer owns the file now
    moved.add_row({2.0});
  }
  EXPECT_FALSE(fs::exists(file.string() + ".partial"));
  EXPECT_EQ(read_text(file), "time_s\n1\n2\n");
}

TEST_F(CsvWriterTest, ExceptionDuringRunLeavesOnlyThePartialFile) {
  const fs::path file = dir_ / "series.csv";
  try {
    CsvWriter csv(file, {"time_s"});
    csv.add_row({1.0});
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(fs::exists(file));
  EXPECT_EQ(read_text(file.string() + ".partial"), "time_s\n1\n");
}

// ---------------------------------------------------------------------------------------------
// RunManifest
// ---------------------------------------------------------------------------------------------

using RunManifestTest = OutputTest;

TEST_F(RunManifestTest, WrittenFileHoldsRunInformationAndFieldsSet) {
  const fs::path file = dir_ / "manifest.json";
  RunManifest manifest("silo dem cases/soy.prm --out runs/soy");
  manifest.set("seed", 7);
  manifest.set("parameters", {{"Geometry", {{"orifice_diameter_m", 0.04}}}});
  manifest.data()["outputs"] = nlohmann::json::array({"discharge.csv", "particles/particles.pvd"});
  manifest.finish(file);

  EXPECT_FALSE(fs::exists(file.string() + ".partial"));
  const std::string text = read_text(file);
  EXPECT_NE(text.find("\n  \"command\": "), std::string::npos) << "not indented by 2:\n" << text;
  const nlohmann::json json = nlohmann::json::parse(text);  // throws if it is not JSON

  EXPECT_EQ(json.at("command"), "silo dem cases/soy.prm --out runs/soy");
  EXPECT_EQ(json.at("version"), silo::app::version());
  EXPECT_EQ(json.at("git_commit"), silo::app::git_commit());
  EXPECT_EQ(json.at("dem_engine"), silo::app::dem_engine());
  const std::regex iso8601(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}Z)");
  const std::string start = json.at("start_time");
  const std::string end = json.at("end_time");
  EXPECT_TRUE(std::regex_match(start, iso8601)) << start;
  EXPECT_TRUE(std::regex_match(end, iso8601)) << end;
  EXPECT_LE(start, end);  // ISO 8601 strings of one format sort by time
  ASSERT_TRUE(json.at("wall_clock_s").is_number());
  EXPECT_GE(json.at("wall_clock_s").get<double>(), 0.0);
  EXPECT_EQ(json.at("seed"), 7);
  EXPECT_EQ(json.at("parameters").at("Geometry").at("orifice_diameter_m").get<double>(), 0.04);
  EXPECT_EQ(json.at("outputs").size(), 2u);
}

TEST_F(RunManifestTest, TimestampsAreIso8601Utc) {
  using std::chrono::system_clock;
  EXPECT_EQ(silo::app::iso8601_utc(system_clock::from_time_t(0)), "1970-01-01T00:00:00Z");
  EXPECT_EQ(silo::app::iso8601_utc(system_clock::from_time_t(1797267792)), "2026-12-14T17:03:12Z");
}

// ---------------------------------------------------------------------------------------------
// ParticleVtkWriter
// ---------------------------------------------------------------------------------------------

using ParticleVtkWriterTest = OutputTest;

// One three-sphere clump (body 42) and a lone sphere of another material (body 7).
ParticleSnapshot clump_snapshot() {
  ParticleSnapshot s;
  s.time_s = 0.125;
  s.position_m = {{0.01, 0.02, 0.30}, {0.0125, 0.02, 0.30}, {0.015, 0.02, 0.30}, {-0.1, 0.0, 1.0 / 3.0}};
  s.radius_m = {3.9e-3, 3.7e-3, 3.9e-3, 3.94e-3};
  s.velocity_m_s = {{0.0, 0.0, -1.0}, {0.1, 0.0, -1.0}, {0.2, 0.0, -1.0}, {3.0, 4.0, 0.0}};
  s.body_id = {42, 42, 42, 7};
  s.material = {1, 1, 1, 2};
  return s;
}

vtkSmartPointer<vtkPolyData> read_vtp(const fs::path& file) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.string().c_str());
  reader->Update();
  EXPECT_EQ(reader->GetErrorCode(), 0u) << file;
  return reader->GetOutput();
}

TEST_F(ParticleVtkWriterTest, SnapshotsReadBackWithVtkAndAreListedInTheCollection) {
  const fs::path out = dir_ / "particles";
  ParticleVtkWriter writer(out);
  EXPECT_EQ(writer.collection_file(), out / "particles.pvd");

  const ParticleSnapshot full = clump_snapshot();
  ParticleSnapshot empty;
  empty.time_s = 1.0 / 3.0;  // needs all 17 digits in the .pvd
  writer.write(full);
  writer.write(empty);
  EXPECT_EQ(writer.snapshots_written(), 2u);

  // The first snapshot, array by array.
  const fs::path first = out / "particles_000000.vtp";
  ASSERT_TRUE(fs::exists(first));
  const std::string first_text = read_text(first);
  EXPECT_NE(first_text.find("format=\"appended\""), std::string::npos);
  EXPECT_NE(first_text.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_NE(first_text.find("encoding=\"raw\""), std::string::npos);
  EXPECT_NE(first_text.find("type=\"UInt64\" Name=\"body_id\""), std::string::npos);
  EXPECT_NE(first_text.find("type=\"Int32\" Name=\"material\""), std::string::npos);

  vtkSmartPointer<vtkPolyData> poly = read_vtp(first);
  ASSERT_NE(poly, nullptr);
  const std::size_t n = full.position_m.size();
  ASSERT_EQ(poly->GetNumberOfPoints(), static_cast<vtkIdType>(n));
  EXPECT_EQ(poly->GetNumberOfVerts(), static_cast<vtkIdType>(n));
  EXPECT_EQ(poly->GetPoints()->GetDataType(), VTK_DOUBLE);
  for (std::size_t i = 0; i < n; ++i) {
    double x[3];
    poly->GetPoint(static_cast<vtkIdType>(i), x);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(x[k], full.position_m[i][k]) << i << "," << k;
  }

  vtkPointData* pd = poly->GetPointData();
  ASSERT_EQ(pd->GetNumberOfArrays(), 6);
  auto double_array = [&](const char* name, int components) {
    vtkDoubleArray* a = vtkDoubleArray::SafeDownCast(pd->GetAbstractArray(name));
    EXPECT_NE(a, nullptr) << name << " missing or not Float64";
    if (a) {
      EXPECT_EQ(a->GetNumberOfComponents(), components) << name;
      EXPECT_EQ(a->GetNumberOfTuples(), static_cast<vtkIdType>(n)) << name;
    }
    return a;
  };
  vtkDoubleArray* radius = double_array("radius_m", 1);
  vtkDoubleArray* diameter = double_array("diameter_m", 1);
  vtkDoubleArray* velocity = double_array("velocity_m_s", 3);
  vtkDoubleArray* speed = double_array("speed_m_s", 1);
  ASSERT_TRUE(radius && diameter && velocity && speed);
  // The reader makes a UInt64 array of the platform's 64-bit type (vtkUnsignedLongArray on
  // Linux), not a vtkTypeUInt64Array: down-cast by value type.
  auto* body_id = vtkArrayDownCast<vtkAOSDataArrayTemplate<vtkTypeUInt64>>(pd->GetAbstractArray("body_id"));
  vtkIntArray* material = vtkIntArray::SafeDownCast(pd->GetAbstractArray("material"));
  ASSERT_NE(body_id, nullptr) << "body_id missing or not UInt64";
  EXPECT_EQ(body_id->GetDataType(), VTK_TYPE_UINT64);
  ASSERT_NE(material, nullptr) << "material missing or not Int32";
  EXPECT_EQ(body_id->GetNumberOfComponents(), 1);
  EXPECT_EQ(material->GetNumberOfComponents(), 1);
  ASSERT_EQ(body_id->GetNumberOfTuples(), static_cast<vtkIdType>(n));
  ASSERT_EQ(material->GetNumberOfTuples(), static_cast<vtkIdType>(n));

  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<vtkIdType>(i);
    EXPECT_EQ(radius->GetValue(id), full.radius_m[i]);
    EXPECT_EQ(diameter->GetValue(id), 2 * full.radius_m[i]);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(velocity->GetTypedComponent(id, k), full.velocity_m_s[i][k]) << i << "," << k;
    const auto& v = full.velocity_m_s[i];
    EXPECT_DOUBLE_EQ(speed->GetValue(id), std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    EXPECT_EQ(body_id->GetValue(id), full.body_id[i]);
    EXPECT_EQ(material->GetValue(id), full.material[i]);
  }
  EXPECT_EQ(speed->GetValue(3), 5.0);  // (3, 4, 0) m/s
  // The three spheres of the clump share their body id.
  EXPECT_EQ(body_id->GetValue(0), body_id->GetValue(1));
  EXPECT_EQ(body_id->GetValue(1), body_id->GetValue(2));
  vtkDataArray* time_value = poly->GetFieldData()->GetArray("TimeValue");
  ASSERT_NE(time_value, nullptr);
  EXPECT_EQ(time_value->GetTuple1(0), full.time_s);

  // The empty snapshot is a valid file with no points and the same (empty) arrays.
  const fs::path second = out / "particles_000001.vtp";
  ASSERT_TRUE(fs::exists(second));
  vtkSmartPointer<vtkPolyData> none = read_vtp(second);
  ASSERT_NE(none, nullptr);
  EXPECT_EQ(none->GetNumberOfPoints(), 0);
  EXPECT_EQ(none->GetNumberOfVerts(), 0);
  for (const char* name : {"radius_m", "diameter_m", "velocity_m_s", "speed_m_s", "body_id", "material"}) {
    vtkAbstractArray* a = none->GetPointData()->GetAbstractArray(name);
    ASSERT_NE(a, nullptr) << name;
    EXPECT_EQ(a->GetNumberOfTuples(), 0) << name;
  }
  EXPECT_EQ(none->GetPointData()->GetAbstractArray("velocity_m_s")->GetNumberOfComponents(), 3);

  // The collection lists both, in order, with their times and relative file names.
  const std::string pvd = read_text(writer.collection_file());
  EXPECT_NE(pvd.find("<VTKFile type=\"Collection\""), std::string::npos) << pvd;
  EXPECT_NE(pvd.find("<Collection>"), std::string::npos) << pvd;
  EXPECT_NE(pvd.find("</Collection>"), std::string::npos) << pvd;
  EXPECT_NE(pvd.find("</VTKFile>"), std::string::npos) << pvd;
  const std::regex data_set(R"re(<DataSet timestep="([^"]*)" [^>]*file="([^"]*)"\s*/>)re");
  std::vector<std::pair<double, std::string>> listed;
  for (std::sregex_iterator it(pvd.begin(), pvd.end(), data_set), end; it != end; ++it)
    listed.emplace_back(parse_double((*it)[1]), (*it)[2]);
  ASSERT_EQ(listed.size(), 2u) << pvd;
  EXPECT_EQ(listed[0].first, 0.125);
  EXPECT_EQ(listed[1].first, 1.0 / 3.0);
  EXPECT_EQ(listed[0].second, "particles_000000.vtp");
  EXPECT_EQ(listed[1].second, "particles_000001.vtp");
  for (const auto& entry : listed)
    EXPECT_TRUE(fs::exists(writer.collection_file().parent_path() / entry.second)) << entry.second;
  EXPECT_NE(pvd.find("part=\"0\""), std::string::npos);

  // No temporary file is left behind.
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_NE(entry.path().extension(), ".partial") << entry.path();
}

TEST_F(ParticleVtkWriterTest, ArraysOfWrongLengthThrow) {
  ParticleVtkWriter writer(dir_);
  const ParticleSnapshot good = clump_snapshot();
  for (int which = 0; which < 5; ++which) {
    ParticleSnapshot bad = good;
    switch (which) {
      case 0:
        bad.radius_m.pop_back();
        break;
      case 1:
        bad.velocity_m_s.push_back({0, 0, 0});
        break;
      case 2:
        bad.body_id.clear();
        break;
      case 3:
        bad.material.pop_back();
        break;
      default:
        bad.position_m.pop_back();
        break;
    }
    EXPECT_THROW(writer.write(bad), std::invalid_argument) << "case " << which;
  }
  EXPECT_EQ(writer.snapshots_written(), 0u);
  EXPECT_FALSE(fs::exists(writer.collection_file()));
  EXPECT_FALSE(fs::exists(dir_ / "particles_000000.vtp"));
}

TEST_F(ParticleVtkWriterTest, TimesMustBeFiniteAndIncrease) {
  ParticleVtkWriter writer(dir_, "beans");
  ParticleSnapshot s = clump_snapshot();
  s.time_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(writer.write(s), std::invalid_argument);
  s.time_s = 1.0;
  writer.write(s);
  EXPECT_THROW(writer.write(s), std::invalid_argument);  // the same time again
  s.time_s = 0.5;
  EXPECT_THROW(writer.write(s), std::invalid_argument);  // back in time
  EXPECT_EQ(writer.snapshots_written(), 1u);
  EXPECT_EQ(writer.collection_file(), dir_ / "beans.pvd");
  EXPECT_TRUE(fs::exists(dir_ / "beans_000000.vtp"));
  EXPECT_FALSE(fs::exists(dir_ / "beans_000001.vtp"));
}

TEST_F(ParticleVtkWriterTest, BasenameMustBePlain) {
  EXPECT_THROW(ParticleVtkWriter(dir_, ""), std::invalid_argument);
  EXPECT_THROW(ParticleVtkWriter(dir_, "sub/particles"), std::invalid_argument);
  EXPECT_THROW(ParticleVtkWriter(dir_, "a\"b"), std::invalid_argument);
  EXPECT_NO_THROW(ParticleVtkWriter(dir_, "soy-12.d40_run"));
}

}  // namespace
