#include "heliflex/recorder.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "heliflex/errors.hpp"

namespace heliflex {

CsvFile::CsvFile(const std::string& path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot open " + path + " for writing");
}
CsvFile::~CsvFile() {
  if (f_) std::fclose(f_);
}
void CsvFile::header(const std::string& line) {
  std::fputs(line.c_str(), f_);
  std::fputc('\n', f_);
  header_written_ = true;
}
void CsvFile::row(const std::string& line) {
  std::fputs(line.c_str(), f_);
  std::fputc('\n', f_);
}
void CsvFile::flush() {
  std::fflush(f_);
}

void append_csv(std::string& line, double v) {
  fmt::format_to(std::back_inserter(line), ",{:.17g}", v);
}

namespace {
std::string in_dir(const std::string& dir, const char* name) {
  std::filesystem::create_directories(dir);
  return (std::filesystem::path(dir) / name).string();
}
void put(std::string& s, double x) {
  append_csv(s, x);
}
template <std::size_t N>
void put(std::string& s, const std::array<double, N>& a) {
  append_csv_all(s, a);
}
void start(std::string& s, std::int64_t step, double t) {
  s.clear();
  fmt::format_to(std::back_inserter(s), "{},{:.17g}", step, t);
}
}  // namespace

constexpr const char* kControlsHeader =
    "step,t[s],theta0[rad],theta1s[rad],theta1c[rad],theta0tr[rad],aux0[N],aux1[N],aux2[N],"
    "aux3[N]";

void parse_record_rate(const std::string& spec, const std::string& option, RecordRates& r) {
  const std::string allowed =
      "TOPIC=every:N, TOPIC one of controls, airframe_state, rotor_loads, rotor_state, "
      "blade_loads, N in [1, 1000000]";
  const auto eq = spec.find('=');
  const std::string topic = spec.substr(0, eq);
  long long* rate = topic == "controls"         ? &r.controls
                    : topic == "airframe_state" ? &r.airframe_state
                    : topic == "rotor_loads"    ? &r.rotor_loads
                    : topic == "rotor_state"    ? &r.rotor_state
                    : topic == "blade_loads"    ? &r.blade_loads
                                                : nullptr;
  const std::string value = eq == std::string::npos ? "" : spec.substr(eq + 1);
  long long n = 0;
  std::size_t used = 0;
  if (rate && value.rfind("every:", 0) == 0) {
    try {
      n = std::stoll(value.substr(6), &used);
    } catch (const std::exception&) {
      used = 0;
    }
  }
  if (!rate || used == 0 || used != value.size() - 6 || n < 1 || n > 1000000)
    throw ConfigError("(command line)", option, "'" + spec + "' is not allowed; " + allowed);
  *rate = n;
}

CsvRecorder::CsvRecorder(const std::string& dir, const RecordRates& rates)
    : dir_(dir),
      rates_(rates),
      controls_(in_dir(dir, "controls.csv")),
      airframe_(in_dir(dir, "airframe_state.csv")),
      loads_(in_dir(dir, "rotor_loads.csv")),
      rotor_state_(in_dir(dir, "rotor_state.csv")),
      blade_loads_(in_dir(dir, "blade_loads.csv")),
      status_(in_dir(dir, "service_status.csv")),
      last_flush_(std::chrono::steady_clock::now()) {
  controls_.header(kControlsHeader);
  airframe_.header(
      "step,t[s],x_earth[m],y_earth[m],z_earth[m],u[m/s],v[m/s],w[m/s],p[rad/s],q[rad/s],"
      "r[rad/s],q_w,q_x,q_y,q_z,phi[rad],theta[rad],psi[rad],u_dot[m/s2],v_dot[m/s2],"
      "w_dot[m/s2],p_dot[rad/s2],q_dot[rad/s2],r_dot[rad/s2]");
  loads_.header(
      "step,t[s],Fx_fus[N],Fy_fus[N],Fz_fus[N],Mx_fus[Nm],My_fus[Nm],Mz_fus[Nm],Fx_O[N],"
      "Fy_O[N],Fz_O[N],Mx_O[Nm],My_O[Nm],Mz_O[Nm],thrust[N],torque[Nm],power[W]");
  status_.header("service,instance,state,step,t[s],heartbeat,message");
}

void CsvRecorder::controls(const ControlSample& c) {
  if (c.step % rates_.controls != 0) return;
  start(line_, c.step, c.t);
  put(line_, c.theta0);
  put(line_, c.theta1s);
  put(line_, c.theta1c);
  put(line_, c.theta0tr);
  put(line_, c.aux);
  controls_.row(line_);
}

void CsvRecorder::airframe(const AirframeSample& a) {
  if (a.step % rates_.airframe_state != 0) return;
  start(line_, a.step, a.t);
  put(line_, a.position);
  put(line_, a.velocity);
  put(line_, a.rates);
  put(line_, a.quaternion);
  put(line_, a.euler);
  put(line_, a.velocity_dot);
  put(line_, a.rates_dot);
  airframe_.row(line_);
}

void CsvRecorder::rotor_loads(const RotorLoadsSample& l) {
  if (l.step % rates_.rotor_loads != 0) return;
  start(line_, l.step, l.t);
  put(line_, l.force_fus);
  put(line_, l.moment_fus);
  put(line_, l.force_hub_o);
  put(line_, l.moment_hub_o);
  put(line_, l.thrust);
  put(line_, l.torque);
  put(line_, l.power);
  loads_.row(line_);
}

void CsvRecorder::rotor_state(const RotorStateSample& s) {
  if (s.step % rates_.rotor_state != 0) return;
  if (!rotor_state_.header_written()) {
    std::string h =
        "step,t[s],azimuth[rad],omega[rad/s],beta0[rad],beta1c[rad],beta1s[rad],zeta0[rad],"
        "zeta1c[rad],zeta1s[rad],theta_el0[rad],theta_el1c[rad],theta_el1s[rad],CT,power[W]";
    for (std::size_t i = 0; i < s.inflow_states.size(); ++i) h += fmt::format(",inflow_{}", i);
    for (std::size_t i = 0; i < s.modal_states.size(); ++i) h += fmt::format(",modal_{}", i);
    rotor_state_.header(h);
  }
  start(line_, s.step, s.t);
  put(line_, s.azimuth);
  put(line_, s.omega);
  put(line_, s.multiblade);
  put(line_, s.torsion_mbc);
  put(line_, s.thrust_coefficient);
  put(line_, s.power);
  for (double x : s.inflow_states) put(line_, x);
  for (double x : s.modal_states) put(line_, x);
  rotor_state_.row(line_);
}

void CsvRecorder::blade_loads(const BladeLoadsSample& b) {
  if (b.step % rates_.blade_loads != 0) return;
  if (!blade_loads_.header_written()) {
    std::string h = "step,t[s],blade,azimuth[rad]";
    for (std::size_t i = 0; i < b.stations.size(); ++i) {
      h += fmt::format(",r{0}[r/R],flap{0}[Nm],lag{0}[Nm],torsion{0}[Nm]", i);
    }
    blade_loads_.header(h);
  }
  start(line_, b.step, b.t);
  fmt::format_to(std::back_inserter(line_), ",{}", b.blade);
  put(line_, b.azimuth);
  for (std::size_t i = 0; i < b.stations.size(); ++i) {
    put(line_, b.stations[i]);
    put(line_, b.flap_moment[i]);
    put(line_, b.lag_moment[i]);
    put(line_, b.torsion_moment[i]);
  }
  blade_loads_.row(line_);
}

void CsvRecorder::status(const std::string& service, const std::string& instance,
                         const std::string& state, long long step, double t,
                         unsigned long long heartbeat, const std::string& message) {
  std::string msg = message;
  for (char& ch : msg)
    if (ch == ',' || ch == '\n') ch = ';';
  status_.row(
      fmt::format("{},{},{},{},{:.17g},{},{}", service, instance, state, step, t, heartbeat, msg));
}

void CsvRecorder::flush() {
  controls_.flush();
  airframe_.flush();
  loads_.flush();
  rotor_state_.flush();
  blade_loads_.flush();
  status_.flush();
  last_flush_ = std::chrono::steady_clock::now();
}

bool parse_csv_numbers(const std::string& line, std::vector<double>& out) {
  out.clear();
  const char* p = line.c_str();
  while (true) {
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(p, &end);
    if (end == p || errno != 0 || !std::isfinite(x)) return false;
    out.push_back(x);
    if (*end == '\0') return true;
    if (*end != ',') return false;
    p = end + 1;
  }
}

std::vector<ControlSample> read_controls_csv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file, "(file)", "cannot be read (a run folder's controls.csv)");
  std::string line;
  if (!std::getline(in, line) || line != kControlsHeader)
    throw ConfigError(file, "line 1",
                      std::string("not a controls.csv: the header must be ") + kControlsHeader);
  std::vector<ControlSample> rows;
  long long n = 1;
  while (std::getline(in, line)) {
    ++n;
    const std::string where = "line " + std::to_string(n);
    ControlSample c;
    std::vector<double> v;
    if (!parse_csv_numbers(line, v) || v.size() != 10 || v[0] != std::floor(v[0]) || v[0] < 0 ||
        v[0] > 1e15)
      throw ConfigError(file, where, "expected a step and 9 finite numbers separated by commas");
    const auto step = static_cast<long long>(v[0]);
    if (step != static_cast<long long>(rows.size()))
      throw ConfigError(file, where,
                        fmt::format("step {} where step {} was due (steps 0, 1, 2, ... in order)",
                                    step, rows.size()));
    c.step = step;
    c.t = v[1];
    c.theta0 = v[2];
    c.theta1s = v[3];
    c.theta1c = v[4];
    c.theta0tr = v[5];
    for (int i = 0; i < 4; ++i)
      c.aux[static_cast<std::size_t>(i)] = v[6 + static_cast<std::size_t>(i)];
    rows.push_back(c);
  }
  return rows;
}

void CsvRecorder::maybe_flush() {
  if (std::chrono::steady_clock::now() - last_flush_ > std::chrono::milliseconds(200)) flush();
}

}  // namespace heliflex
