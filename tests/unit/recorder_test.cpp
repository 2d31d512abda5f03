// The recorder's formats: the same samples recorded as CSV and as HDF5 (then converted with
// hdf5_to_csv) give byte-identical files, with the recording rates applied alike; the HDF5
// datasets carry their columns and units; a file that is not a heliflex recording is refused
// naming it.
#include "heliflex/recorder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "heliflex/errors.hpp"

namespace heliflex {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void record_some(Recorder& r) {
  for (std::int64_t k = 0; k < 700; ++k) {  // more than a 256-row block
    const double t = 0.002 * static_cast<double>(k);
    ControlSample c;
    c.step = k, c.t = t, c.theta0 = 0.1 + 1e-3 * std::sin(t), c.aux[2] = -1.0 / 3.0;
    r.record(c);
    AirframeSample a;
    a.step = k + 1, a.t = t + 0.002, a.velocity = {40.0, 1e-17, -2.5}, a.euler = {0.1, -0.2, t};
    r.record(a);
    RotorLoadsSample l;
    l.step = k, l.t = t, l.thrust = 21000 + t, l.power = 2.3e5;
    r.record(l);
    RotorStateSample s;
    s.step = k, s.t = t, s.azimuth = std::fmod(44.4 * t, 6.283185307179586);
    s.inflow_states = {0.05, 1e-300, -0.01};
    s.modal_states = {1, 2, 3, 4, 5, 6};
    r.record(s);
    for (int b = 1; b <= 4; ++b) {
      BladeLoadsSample bl;
      bl.step = k, bl.t = t, bl.blade = b, bl.azimuth = 1.5 * b;
      bl.stations = {0.144, 0.4};
      bl.flap_moment = {1000.0 * b, -3.0};
      bl.lag_moment = {2.0, 2.5};
      bl.torsion_moment = {-0.125, 7e9};
      r.record(bl);
    }
  }
}

const char* const kTopics[] = {"controls.csv", "airframe_state.csv", "rotor_loads.csv",
                               "rotor_state.csv", "blade_loads.csv"};

TEST(Recorder, Hdf5ConvertsToTheCsvRecordingByteForByte) {
  const auto dir = std::filesystem::temp_directory_path() / "heliflex-recorder-test";
  std::filesystem::remove_all(dir);
  RecordRates rates;
  parse_record_rate("rotor_state=every:3", "--record", rates);
  parse_record_rate("blade_loads=every:7", "--record", rates);
  {
    Recorder csv((dir / "csv").string(), rates);
    record_some(csv);
    Recorder h5((dir / "h5").string(), rates, RecordFormat::kHdf5);
    record_some(h5);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "h5" / "controls.csv"));
  hdf5_to_csv((dir / "h5" / "recording.h5").string(), (dir / "conv").string());
  for (const char* f : kTopics) {
    const std::string a = read(dir / "csv" / f);
    EXPECT_GT(a.size(), 1000u) << f;
    EXPECT_EQ(a, read(dir / "conv" / f)) << f;
  }
  EXPECT_NE(read(dir / "csv" / "blade_loads.csv").find("\n693,1.3860000000000001,4,"),
            std::string::npos);  // step 693 = 99 x 7 kept, blade an integer
  // Compression: the HDF5 file is smaller than the CSV files together.
  std::uintmax_t csv_bytes = 0;
  for (const char* f : kTopics) csv_bytes += std::filesystem::file_size(dir / "csv" / f);
  EXPECT_LT(std::filesystem::file_size(dir / "h5" / "recording.h5"), csv_bytes);
  // Refusals name the file.
  std::ofstream(dir / "text.h5") << "not hdf5\n";
  try {
    hdf5_to_csv((dir / "text.h5").string(), (dir / "x").string());
    ADD_FAILURE() << "a text file was converted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("text.h5: (file): is not an HDF5 file"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse_record_format("parquet", "--format"), ConfigError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace heliflex
