// heliflex-view (heliflex/view.hpp): the page is services/view/page.html, compiled in.
#include "heliflex/view.hpp"

#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>
#include <tuple>
#include <vector>

#include "heliflex/control_schedule.hpp"
#include "heliflex/dds/convert.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/recorder.hpp"
#include "heliflex/scenario.hpp"

// Last: cpp-httplib brings <resolv.h>, whose macro _res breaks Eigen's headers after it.
#include <httplib.h>

namespace heliflex::dds {

// view_page.cpp (cmake/embed_view_page.cmake): the page, and uPlot's script, style and licence
// as npm fetched them at build time.
extern const char* const kViewPage;
extern const char* const kViewPlotScript;
extern const char* const kViewPlotStyle;
extern const char* const kViewPlotLicense;

namespace {

constexpr double kDeg = 180 / std::numbers::pi;
constexpr double kKnot = 0.514444;  // m/s

// JSON put into the page's script: '<' (only ever inside a string) as \u003c, so that no text
// from the domain (a run id, a service's message) can close the script element.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

// The values the page plots over time, as the frame has them (section, key; section "": the
// frame's own); t first. The one list: /history sends it to the page as `columns`, and the page
// keeps and extends its history by it.
constexpr std::array<std::tuple<const char*, const char*, const char*>, 14> kHistory{{
    {"t", "", "t"},
    {"step", "", "step"},
    {"p", "display", "p_deg_s"},
    {"q", "display", "q_deg_s"},
    {"r", "display", "r_deg_s"},
    {"roll", "display", "roll_deg"},
    {"pitch", "display", "pitch_deg"},
    {"thrust", "rotor", "thrust_kn"},
    {"power", "rotor", "power_kw"},
    {"theta0", "controls", "theta0_deg"},
    {"theta1s", "controls", "theta1s_deg"},
    {"theta1c", "controls", "theta1c_deg"},
    {"theta0tr", "controls", "theta0tr_deg"},
    {"altitude", "display", "altitude_m"},
}};
constexpr std::size_t kEvents = 12;  // the newest service events a frame carries
constexpr double kHistoryS = 20;     // s of simulated time plotted, as the page's `span`

// The newest frame for every client, and the replay's transport controls.
class FrameStore {
 public:
  // A new frame; its plotted values join the history (the last kHistoryS of simulated time)
  // when it is of a new step. An earlier step (a new run, a replay sought back) restarts it.
  void publish(const nlohmann::json& f) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      frame_ = f.dump();
      ++sequence_;
      if (f.contains("display")) {
        const long long step = f["step"];
        const double t = f["t"];
        if (step < history_step_ || f.value("run_id", "") != history_run_) history_.clear();
        history_run_ = f.value("run_id", "");
        if (step != history_step_) {
          std::array<double, kHistory.size()> point{};
          for (std::size_t i = 0; i < kHistory.size(); ++i) {
            const auto& [name, section, key] = kHistory[i];
            if (*section == '\0')
              point[i] = f[key].get<double>();
            else if (f.contains(section) && f[section].contains(key))
              point[i] = f[section][key].get<double>();
            else
              point[i] = std::numeric_limits<double>::quiet_NaN();  // not seen yet: a gap
          }
          history_.push_back(point);
          history_step_ = step;
          while (!history_.empty() && history_.front()[0] < t - kHistoryS) history_.pop_front();
        }
      }
    }
    cv_.notify_all();
  }
  // The history as JSON columns by kHistory's names, as the page keeps it (gaps as null), and
  // `columns`: kHistory itself ([name, section, key] each).
  std::string history() const {
    std::lock_guard<std::mutex> lk(mu_);
    nlohmann::json h;
    h["columns"] = nlohmann::json::array();
    for (const auto& [name, section, key] : kHistory) h["columns"].push_back({name, section, key});
    for (std::size_t i = 0; i < kHistory.size(); ++i) {
      nlohmann::json col = nlohmann::json::array();
      for (const auto& point : history_)
        col.push_back(std::isfinite(point[i]) ? nlohmann::json(point[i]) : nlohmann::json());
      h[std::get<0>(kHistory[i])] = col;
    }
    return h.dump();
  }
  std::string latest() const {
    std::lock_guard<std::mutex> lk(mu_);
    return frame_;
  }
  // Waits (at most `timeout`) for a frame newer than `seen`; false on timeout or when stopping.
  bool next(unsigned long long& seen, std::string& out, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lk(mu_);
    if (!cv_.wait_for(lk, timeout, [&] { return stopping_ || sequence_ != seen; })) return false;
    if (stopping_) return false;
    seen = sequence_;
    out = frame_;
    return true;
  }
  void stop() {
    {
      std::lock_guard<std::mutex> lk(mu_);
      stopping_ = true;
    }
    cv_.notify_all();
  }
  std::atomic<bool> playing{true};
  std::atomic<double> speed{1.0};
  std::atomic<long long> seek_step{-1};

 private:
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::string frame_ = "{}";
  unsigned long long sequence_ = 0;
  std::deque<std::array<double, kHistory.size()>> history_;
  long long history_step_ = -1;
  std::string history_run_;
  bool stopping_ = false;
};

// The HTTP side: GET / (the page), /state (the newest frame as JSON), /history (the plotted
// values of the last 20 s), /events (server-sent events, one frame per message),
// /control?play=0|1&speed=X&seek=STEP (replay only).
class HttpServer {
 public:
  HttpServer(FrameStore& store, bool replay) : store_(store) {
    // SO_REUSEADDR only: cpp-httplib's default also sets SO_REUSEPORT, with which a second
    // view on a taken port would bind too and share it silently.
    server_.set_socket_options([](int sock) {
      const int yes = 1;
      setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    });
    // The page comes with the newest frame in it, drawn before the page has loaded; the
    // events then keep it current.
    server_.Get("/", [this](const httplib::Request&, httplib::Response& res) {
      std::string page(kViewPage);
      for (const auto& [mark, json] :
           {std::pair<std::string, std::string>{"/*FRAME*/null", store_.latest()},
            {"/*HISTORY*/null", store_.history()}})
        if (const auto at = page.find(mark); at != std::string::npos)
          page.replace(at, mark.size(), script_safe(json));
      res.set_header("Cache-Control", "no-store");
      res.set_content(page, "text/html; charset=utf-8");
    });
    // The plotting library, served from the binary (the page needs no other host).
    for (const auto& [path, body, type] :
         {std::tuple{"/lib/uPlot.iife.min.js", kViewPlotScript, "text/javascript"},
          {"/lib/uPlot.min.css", kViewPlotStyle, "text/css"},
          {"/lib/uPlot.LICENSE", kViewPlotLicense, "text/plain"}})
      server_.Get(path, [body, type](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "max-age=3600");
        res.set_content(body, type);
      });
    server_.Get("/history", [this](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-store");
      res.set_content(store_.history(), "application/json");
    });
    server_.Get("/state", [this](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-store");
      res.set_content(store_.latest(), "application/json");
    });
    server_.Get("/events", [this](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-store");
      auto seen = std::make_shared<unsigned long long>(0);
      res.set_chunked_content_provider(
          "text/event-stream", [this, seen](std::size_t, httplib::DataSink& sink) {
            std::string frame;
            if (store_.next(*seen, frame, std::chrono::milliseconds(1000))) {
              const std::string msg = "data: " + frame + "\n\n";
              return sink.write(msg.data(), msg.size());
            }
            const std::string keepalive = ": keep-alive\n\n";
            return !stopped_ && sink.write(keepalive.data(), keepalive.size());
          });
    });
    server_.Get("/control", [this, replay](const httplib::Request& req, httplib::Response& res) {
      if (!replay) {
        res.status = 403;
        res.set_content("a live view is read-only: /control is for --replay", "text/plain");
        return;
      }
      try {
        if (req.has_param("play")) store_.playing = req.get_param_value("play") != "0";
        if (req.has_param("speed")) {
          const double s = std::stod(req.get_param_value("speed"));
          if (!(s >= 0.01 && s <= 100)) throw std::invalid_argument("speed");
          store_.speed = s;
        }
        if (req.has_param("seek")) store_.seek_step = std::stoll(req.get_param_value("seek"));
      } catch (const std::exception&) {
        res.status = 400;
        res.set_content("play=0|1, speed in [0.01, 100], seek=STEP", "text/plain");
        return;
      }
      res.set_content("ok", "text/plain");
    });
  }
  // Binds (ConfigError naming --http if it cannot) and serves on a thread.
  void start(const std::string& host, int port) {
    if (!server_.bind_to_port(host, port))
      throw ConfigError("(command line)", "--http",
                        host + ":" + std::to_string(port) +
                            " cannot be listened on (taken, or not an address of this host)");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    spdlog::info("live view on http://{}:{}/", host, port);
  }
  void stop() {
    stopped_ = true;
    store_.stop();
    server_.stop();
    if (thread_.joinable()) thread_.join();
  }
  ~HttpServer() { stop(); }

 private:
  FrameStore& store_;
  httplib::Server server_;
  std::thread thread_;
  std::atomic<bool> stopped_{false};
};

// ---- live ----------------------------------------------------------------------------------

class LiveView {
 public:
  LiveView(const CommonCli& cli, const ViewOptions& o, FrameStore& store)
      : o_(o),
        store_(store),
        node_(observer_dds(cli.dds), "heliflex-view"),
        status_(node_, kObserverService, o.name),
        peers_(node_),
        config_r_(node_, topic::kRunConfig, QosClass::kState),
        summary_r_(node_, topic::kRunSummary, QosClass::kState),
        // Best effort and decimated by the writers to the display rate: a view needs only the
        // newest samples, and the writers send it only those (min_separation_filter.hpp).
        controls_r_(node_, topic::kControlInputs, QosClass::kData, true, 1.0 / o.rate_hz),
        airframe_r_(node_, topic::kAirframeState, QosClass::kData, true, 1.0 / o.rate_hz),
        loads_r_(node_, topic::kRotorLoads, QosClass::kData, true, 1.0 / o.rate_hz),
        rotor_state_r_(node_, topic::kRotorState, QosClass::kData, true, 1.0 / o.rate_hz),
        trim_r_(node_, topic::kTrimResult, QosClass::kState),
        pilot_r_(node_, topic::kPilotInput, QosClass::kPilot, true) {
    status_.set_note("live view");
  }

  int run() {
    const auto period = std::chrono::duration<double>(1.0 / o_.rate_hz);
    auto next = SteadyClock::now();
    while (!g_stop_requested) {
      next += std::chrono::duration_cast<SteadyClock::duration>(period);
      std::this_thread::sleep_until(next);
      if (SteadyClock::now() > next + std::chrono::milliseconds(500)) next = SteadyClock::now();
      drain();
      store_.publish(frame());
    }
    status_.set_state(heliflex::SERVICE_DONE);
    return exit_code::kSignal;
  }

 private:
  void drain() {
    heliflex::RunConfig c;
    while (config_r_.take(c)) {
      if (c.run_id() == run_id_) continue;
      run_id_ = c.run_id();
      dt_ = c.dt();
      n_steps_ = c.n_steps();
      first_step_ = c.first_step();
      finished_.clear();
      airframe_.reset();
      controls_.reset();
      loads_.reset();
      rotor_state_.reset();
      first_seen_.reset();
      pilot_.reset();
      events_.clear();
      last_peer_.clear();
      peers_.set_run(run_id_);
      status_.set_run(run_id_);
      status_.set_state(heliflex::SERVICE_RUNNING);
      try {
        const Scenario s = parse_scenario(c.scenario_yaml(), c.scenario_name());
        paced_ = s.pacing.mode != PacingMode::kAsFastAsPossible;
        factor_ = s.pacing.real_time_factor;
        reference_ = control_reference(s);
      } catch (const std::exception& e) {
        paced_ = false;
        reference_ = ControlReference{};
        reference_.problem = e.what();
      }
      if (!reference_.problem.empty())
        spdlog::info("no stick positions or trim marks: {}", reference_.problem);
      spdlog::info("showing run {}", run_id_);
    }
    heliflex::RunSummary sum;
    while (summary_r_.take(sum))
      if (sum.run_id() == run_id_) finished_ = sum.status();
    heliflex::TrimResult trim;
    while (trim_r_.take(trim))
      if (trim.run_id() == run_id_ && trim.converged() && reference_.trim)
        trimmed_controls(trim, *reference_.trim);
    // A pilot's input counts while fresh (a stick that stopped is no longer shown as flying).
    heliflex::PilotInput pilot;
    while (pilot_r_.take(pilot)) {
      PilotSample p;
      from_idl(pilot, p);
      if (pilot_sample_problem(p).empty()) pilot_ = {SteadyClock::now(), p};
    }
    if (pilot_ && seconds_since(pilot_->first) > 1.0) pilot_.reset();
    peers_.poll();
    note_events();
    take_newest(airframe_r_, airframe_msg_, airframe_);
    take_newest(controls_r_, controls_msg_, controls_);
    take_newest(loads_r_, loads_msg_, loads_);
    take_newest(rotor_state_r_, rotor_state_msg_, rotor_state_);
    if (airframe_ && !first_seen_) first_seen_ = {SteadyClock::now(), airframe_->t};
  }

  template <class R, class M, class S>
  void take_newest(R& reader, M& msg, std::optional<S>& newest) {
    S s;
    while (reader.take(msg)) {
      if (msg.run_id() != run_id_) continue;
      from_idl(msg, s);
      if (!newest || s.step > newest->step) newest = s;
    }
  }

  // The services' state changes (and a service falling silent) as they happen, the newest
  // kEvents of them, with the run's step at the time.
  void note_events() {
    for (const auto& [name, p] : peers_.peers()) {
      if (p.run_id != run_id_) continue;
      // Silent: no heartbeat for 1 s from a service that had not finished (one that is done
      // or failed may leave).
      const bool finished = p.state == heliflex::SERVICE_DONE || p.state == heliflex::SERVICE_ERROR;
      const std::string state = p.alive(1.0) || finished ? state_name(p.state) : "SILENT";
      const std::string key = state + "|" + p.message;
      auto& last = last_peer_[name];
      if (last == key) continue;
      last = key;
      events_.push_back({{"step", airframe_ ? airframe_->step : -1},
                         {"service", name},
                         {"state", state},
                         {"message", p.message}});
      if (events_.size() > kEvents) events_.pop_front();
    }
    if (!finished_.empty() && last_peer_["run"] != finished_) {
      last_peer_["run"] = finished_;
      events_.push_back({{"step", airframe_ ? airframe_->step : -1},
                         {"service", "run"},
                         {"state", finished_ == "ok" ? "DONE" : "ERROR"},
                         {"message", "ended: " + finished_}});
    }
  }

  nlohmann::json frame() const {
    ViewSamples v;
    v.airframe = airframe_ ? &*airframe_ : nullptr;
    v.controls = controls_ ? &*controls_ : nullptr;
    v.loads = loads_ ? &*loads_ : nullptr;
    v.rotor = rotor_state_ ? &*rotor_state_ : nullptr;
    v.pilot = pilot_ ? &pilot_->second : nullptr;
    v.trim = reference_.trim ? &*reference_.trim : nullptr;
    v.travel = reference_.travel ? &*reference_.travel : nullptr;
    nlohmann::json f = view_frame(v);
    f["events"] = nlohmann::json(std::vector<nlohmann::json>(events_.begin(), events_.end()));
    if (!reference_.problem.empty()) f["controls_note"] = reference_.problem;
    f["source"] = "live";
    f["run_id"] = run_id_;
    f["dt"] = dt_;
    f["n_steps"] = n_steps_;
    f["first_step"] = first_step_;
    f["status"] = run_id_.empty() ? "waiting for a run" : finished_.empty() ? "running" : finished_;
    // Real-time margin of a paced run: simulated time ahead (+) or behind (-) of the wall
    // clock since this view saw the run's first state (the view's own estimate).
    if (paced_ && first_seen_ && airframe_ && finished_.empty())
      f["real_time_margin_s"] =
          (airframe_->t - first_seen_->second) / factor_ - seconds_since(first_seen_->first);
    nlohmann::json services = nlohmann::json::array();
    for (const auto& [name, p] : peers_.peers()) {
      if (p.run_id != run_id_) continue;
      services.push_back({{"name", name},
                          {"state", state_name(p.state)},
                          {"step", p.step},
                          {"message", p.message},
                          {"alive", p.alive(1.0)}});
    }
    f["services"] = services;
    return f;
  }

  ViewOptions o_;
  FrameStore& store_;
  Node node_;
  StatusPublisher status_;
  PeerTracker peers_;
  Reader<heliflex::RunConfig, heliflex::RunConfigPubSubType> config_r_;
  Reader<heliflex::RunSummary, heliflex::RunSummaryPubSubType> summary_r_;
  Reader<heliflex::ControlInputs, heliflex::ControlInputsPubSubType> controls_r_;
  Reader<heliflex::AirframeState, heliflex::AirframeStatePubSubType> airframe_r_;
  Reader<heliflex::RotorLoads, heliflex::RotorLoadsPubSubType> loads_r_;
  Reader<heliflex::RotorState, heliflex::RotorStatePubSubType> rotor_state_r_;
  Reader<heliflex::TrimResult, heliflex::TrimResultPubSubType> trim_r_;
  Reader<heliflex::PilotInput, heliflex::PilotInputPubSubType> pilot_r_;
  std::deque<nlohmann::json> events_;
  std::map<std::string, std::string> last_peer_;
  ControlReference reference_;
  std::optional<std::pair<SteadyClock::time_point, PilotSample>> pilot_;
  heliflex::RotorState rotor_state_msg_;
  std::optional<RotorStateSample> rotor_state_;
  heliflex::ControlInputs controls_msg_;
  heliflex::AirframeState airframe_msg_;
  heliflex::RotorLoads loads_msg_;
  std::optional<AirframeSample> airframe_;
  std::optional<ControlSample> controls_;
  std::optional<RotorLoadsSample> loads_;
  std::optional<std::pair<SteadyClock::time_point, double>> first_seen_;
  std::string run_id_, finished_;
  double dt_ = 0, factor_ = 1;
  long long n_steps_ = 0, first_step_ = 0;
  bool paced_ = false;
};

// ---- replay --------------------------------------------------------------------------------

// A CSV recording: the header's names without their units ("u[m/s]" -> "u"), rows of numbers.
struct Table {
  std::string header;  // the header line as recorded
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const char* name) const { return rows[row][column.at(name)]; }
};

Table read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw ConfigError(path, "(file)",
                      "cannot be read (the run folder's CSV recording; "
                      "an HDF5 one converts with heliflex-report --to-csv)");
  Table t;
  std::string line;
  std::getline(in, line);
  t.header = line;
  std::stringstream header(line);
  std::string name;
  for (std::size_t i = 0; std::getline(header, name, ','); ++i)
    t.column[name.substr(0, name.find('['))] = i;
  std::vector<double> row;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (!parse_csv_numbers(line, row))
      throw ConfigError(path, "row " + std::to_string(t.rows.size() + 2),
                        "not a line of finite numbers separated by commas");
    if (row.size() != t.column.size())
      throw ConfigError(path, "row " + std::to_string(t.rows.size() + 2),
                        std::to_string(row.size()) + " values, the header has " +
                            std::to_string(t.column.size()));
    t.rows.push_back(row);
  }
  return t;
}

// The step inputs' rows, by their field lists (message_fields.hpp); a file whose header is not
// the list's is refused naming it.
template <MessageFields S>
void check_header(const Table& t, const std::string& file) {
  if (t.header != csv_header<S>())
    throw ConfigError(file, "line 1",
                      "not a heliflex recording: the header must be " + csv_header<S>());
}
template <MessageFields S>
S sample_row(const Table& t, std::size_t i) {
  return from_csv_values<S>(t.rows[i].data());
}
RotorStateSample rotor_state_row(const Table& t, std::size_t i) {
  RotorStateSample r;
  r.step = static_cast<std::int64_t>(t.at(i, "step"));
  r.t = t.at(i, "t");
  r.azimuth = t.at(i, "azimuth");
  const char* names[] = {"beta0", "beta1c", "beta1s", "zeta0", "zeta1c", "zeta1s"};
  for (std::size_t j = 0; j < 6; ++j) r.multiblade[j] = t.at(i, names[j]);
  return r;
}
// The newest row of `t` whose step is at most `step` (rows in step order), or none.
std::optional<std::size_t> row_at(const Table& t, long long step) {
  std::size_t lo = 0, hi = t.rows.size();
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (t.at(mid, "step") <= static_cast<double>(step))
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo == 0) return std::nullopt;
  return lo - 1;
}

// An HDF5 recording (RUN/recording.h5 and no CSV) is replayed from its CSV conversion
// (hdf5_to_csv, as heliflex-report --to-csv), in a temporary folder removed at the end.
class ReplayFolder {
 public:
  explicit ReplayFolder(const std::string& run) : dir_(run) {
    namespace fs = std::filesystem;
    if (fs::exists(fs::path(run) / "airframe_state.csv") ||
        !fs::exists(fs::path(run) / "recording.h5"))
      return;
    std::string tmpl = (fs::temp_directory_path() / "heliflex-view.XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot make a temporary folder");
    temp_ = dir_ = tmpl;
    hdf5_to_csv((fs::path(run) / "recording.h5").string(), dir_);
    spdlog::info("replaying the HDF5 recording of {} (converted to CSV in {})", run, dir_);
  }
  ~ReplayFolder() {
    std::error_code ec;
    if (!temp_.empty()) std::filesystem::remove_all(temp_, ec);
  }
  ReplayFolder(const ReplayFolder&) = delete;
  ReplayFolder& operator=(const ReplayFolder&) = delete;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_, temp_;
};

// The stick's reference of a run folder: its scenario.yaml's (control_reference), with the
// trim of its trim_result.csv when it converged.
ControlReference replay_reference(const std::string& dir) {
  ControlReference ref;
  const std::string file = dir + "/scenario.yaml";
  try {
    ref = control_reference(load_scenario_file(file));
  } catch (const std::exception& e) {
    ref.problem = e.what();
  }
  if (ref.trim && std::filesystem::exists(dir + "/trim_result.csv")) {
    const Table t = read_table(dir + "/trim_result.csv");
    if (!t.rows.empty() && t.column.count("theta0") && t.at(0, "converged") == 1) {
      ref.trim->theta0 = t.at(0, "theta0");
      ref.trim->theta1s = t.at(0, "theta1s");
      ref.trim->theta1c = t.at(0, "theta1c");
      ref.trim->theta0tr = t.at(0, "theta0tr");
    }
  }
  return ref;
}

// The recorded services' state changes (service_status.csv, whose messages have no commas):
// the events of the live view, each at the step its service had reached.
std::vector<nlohmann::json> replay_events(const std::string& dir) {
  std::vector<nlohmann::json> events;
  std::ifstream in(dir + "/service_status.csv");
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::string> last;
  while (std::getline(in, line)) {
    std::vector<std::string> cell;
    std::stringstream ss(line);
    std::string c;
    while (cell.size() < 6 && std::getline(ss, c, ',')) cell.push_back(c);
    std::getline(ss, c);
    cell.push_back(c);
    if (cell.size() != 7 || cell[0] == kObserverService) continue;
    const std::string key = cell[2] + "|" + cell[6];
    if (last[cell[0]] == key) continue;
    last[cell[0]] = key;
    events.push_back({{"step", std::strtoll(cell[3].c_str(), nullptr, 10)},
                      {"service", cell[0]},
                      {"state", cell[2]},
                      {"message", cell[6]}});
  }
  return events;
}

int replay(const ViewOptions& o, FrameStore& store) {
  const ReplayFolder folder(o.replay_dir);
  const std::string& dir = folder.dir();
  const Table af = read_table(dir + "/airframe_state.csv");
  const Table ct = read_table(dir + "/controls.csv");
  const Table rl = read_table(dir + "/rotor_loads.csv");
  const Table rs = read_table(dir + "/rotor_state.csv");
  check_header<AirframeSample>(af, dir + "/airframe_state.csv");
  check_header<ControlSample>(ct, dir + "/controls.csv");
  check_header<RotorLoadsSample>(rl, dir + "/rotor_loads.csv");
  if (af.rows.size() < 2) throw ConfigError(dir + "/airframe_state.csv", "(rows)", "fewer than 2");
  const long long first = static_cast<long long>(af.at(0, "step"));
  const long long last = static_cast<long long>(af.at(af.rows.size() - 1, "step"));
  const double dt = af.at(1, "t") - af.at(0, "t");
  const ControlReference reference = replay_reference(dir);
  if (!reference.problem.empty())
    spdlog::info("no stick positions or trim marks: {}", reference.problem);
  const std::vector<nlohmann::json> events = replay_events(dir);
  store.speed = o.replay_speed;
  spdlog::info("replaying {}: steps {}..{}, {:.1f} s", dir, first, last,
               af.at(af.rows.size() - 1, "t") - af.at(0, "t"));
  // The frame of step k (each table's newest row at or before it).
  const auto frame_at = [&](long long k) {
    const auto ia = row_at(af, k), ic = row_at(ct, k), il = row_at(rl, k), is = row_at(rs, k);
    const AirframeSample a = sample_row<AirframeSample>(af, *ia);
    std::optional<ControlSample> c;
    std::optional<RotorLoadsSample> l;
    if (ic) c = sample_row<ControlSample>(ct, *ic);
    if (il) l = sample_row<RotorLoadsSample>(rl, *il);
    std::optional<RotorStateSample> rot;
    if (is && rs.column.count("beta0")) rot = rotor_state_row(rs, *is);
    ViewSamples v;
    v.airframe = &a;
    v.controls = c ? &*c : nullptr;
    v.loads = l ? &*l : nullptr;
    v.rotor = rot ? &*rot : nullptr;
    v.trim = reference.trim ? &*reference.trim : nullptr;
    v.travel = reference.travel ? &*reference.travel : nullptr;
    nlohmann::json f = view_frame(v);
    nlohmann::json shown = nlohmann::json::array();
    for (const auto& e : events)
      if (e["step"].get<long long>() <= k) shown.push_back(e);
    while (shown.size() > kEvents) shown.erase(shown.begin());
    f["events"] = shown;
    if (!reference.problem.empty()) f["controls_note"] = reference.problem;
    f["source"] = "replay";
    f["run_id"] = o.replay_dir;
    f["dt"] = dt;
    f["first_step"] = first;
    f["n_steps"] = last + 1;
    f["status"] = k >= last ? "replay finished" : store.playing ? "replaying" : "paused";
    f["replay"] = {{"playing", store.playing.load()}, {"speed", store.speed.load()}};
    f["services"] = nlohmann::json::array();
    return f;
  };
  double step_f = static_cast<double>(first);
  const auto period = std::chrono::duration<double>(1.0 / o.rate_hz);
  auto next = SteadyClock::now();
  while (!g_stop_requested) {
    next += std::chrono::duration_cast<SteadyClock::duration>(period);
    std::this_thread::sleep_until(next);
    if (SteadyClock::now() > next + std::chrono::milliseconds(500)) next = SteadyClock::now();
    const long long seek = store.seek_step.exchange(-1);
    if (seek >= 0) step_f = static_cast<double>(std::clamp(seek, first, last));
    if (store.playing)
      step_f = std::min(static_cast<double>(last), step_f + store.speed * period.count() / dt);
    const auto k = static_cast<long long>(step_f);
    // Sought: the plots' history is the recording's before the step (at the display rate).
    if (seek >= 0) {
      const auto stride = std::max(1LL, std::llround(period.count() / dt));
      for (long long kk = std::max(first, k - std::llround(kHistoryS / dt)); kk < k; kk += stride)
        store.publish(frame_at(kk));
    }
    store.publish(frame_at(k));
  }
  return exit_code::kSignal;
}

}  // namespace

std::string default_view_name() {
  return default_observer_name("view");
}

void parse_http_address(const std::string& text, std::string& host, int& port) {
  parse_host_port(text, "--http", text, "expected ADDR:PORT, e.g. 127.0.0.1:8080", host, port);
}

namespace {

nlohmann::json blade_angles_deg(const ControlSample& c) {
  return {{"theta0_deg", c.theta0 * kDeg},
          {"theta1s_deg", c.theta1s * kDeg},
          {"theta1c_deg", c.theta1c * kDeg},
          {"theta0tr_deg", c.theta0tr * kDeg}};
}
nlohmann::json stick_json(const PilotSample& p) {
  return {{"collective", p.collective},
          {"longitudinal", p.longitudinal},
          {"lateral", p.lateral},
          {"pedals", p.pedals}};
}

}  // namespace

nlohmann::json view_frame(const ViewSamples& s) {
  const AirframeSample* a = s.airframe;
  const ControlSample* c = s.controls;
  const RotorLoadsSample* l = s.loads;
  const RotorStateSample* r = s.rotor;
  nlohmann::json f;
  if (a) {
    const Eigen::Quaterniond q(a->quaternion[0], a->quaternion[1], a->quaternion[2],
                               a->quaternion[3]);
    const Eigen::Vector3d v(a->velocity[0], a->velocity[1], a->velocity[2]);
    const Eigen::Vector3d v_earth = q * v;  // fus -> earth (north, east, down)
    f["step"] = a->step;
    f["t"] = a->t;
    f["airframe"] = {{"step", a->step},      {"t", a->t},           {"x", a->position[0]},
                     {"y", a->position[1]},  {"z", a->position[2]}, {"u", a->velocity[0]},
                     {"v", a->velocity[1]},  {"w", a->velocity[2]}, {"p", a->rates[0]},
                     {"q", a->rates[1]},     {"r", a->rates[2]},    {"phi", a->euler[0]},
                     {"theta", a->euler[1]}, {"psi", a->euler[2]}};
    double heading = std::fmod(a->euler[2] * kDeg, 360.0);
    if (heading < 0) heading += 360.0;
    if (heading >= 360.0) heading -= 360.0;  // -1e-17 deg + 360 rounds to 360
    // Approximation named: still air, so the airspeed is the speed over the ground.
    f["display"] = {{"airspeed_kt", v.norm() / kKnot},    {"altitude_m", -a->position[2]},
                    {"vertical_speed_m_s", -v_earth.z()}, {"heading_deg", heading},
                    {"roll_deg", a->euler[0] * kDeg},     {"pitch_deg", a->euler[1] * kDeg},
                    {"p_deg_s", a->rates[0] * kDeg},      {"q_deg_s", a->rates[1] * kDeg},
                    {"r_deg_s", a->rates[2] * kDeg}};
  }
  if (c) {
    f["controls"] = blade_angles_deg(*c);
    f["controls"]["step"] = c->step;
  }
  if (s.trim) f["trim"] = blade_angles_deg(*s.trim);
  // The stick: a live pilot's own positions; else, with the travel, the positions the blade
  // angles correspond to (a SCAS increment or a scripted input included). The trim marks: the
  // trim's positions (the travel's centre when the aircraft's travel is centred on the trim).
  if (s.pilot) {
    f["stick"] = stick_json(*s.pilot);
    f["stick"]["from"] = "pilot";
  } else if (c && s.trim && s.travel) {
    f["stick"] = stick_json(stick_positions(*s.travel, *s.trim, *c));
    f["stick"]["from"] = "blade angles";
  }
  if (s.trim && s.travel)
    f["stick_trim"] = stick_json(stick_positions(*s.travel, *s.trim, *s.trim));
  // Each blade angle's range over its control's travel (about this trim), for the bars.
  if (s.travel && s.trim) {
    PilotSample lo, hi;
    lo.collective = 0;
    lo.longitudinal = lo.lateral = lo.pedals = -1;
    hi.collective = hi.longitudinal = hi.lateral = hi.pedals = 1;
    const nlohmann::json a = blade_angles_deg(blade_angles(*s.travel, *s.trim, lo));
    const nlohmann::json b = blade_angles_deg(blade_angles(*s.travel, *s.trim, hi));
    for (const auto& [key, value] : a.items())
      f["range_deg"][key] = nlohmann::json::array({value, b[key]});
  }
  if (r) {
    // Tip equivalent angles over the azimuth, beta(psi) = beta0 + beta1c cos psi + beta1s sin
    // psi (and zeta alike): the first harmonics the multiblade coordinates carry, every 10 deg.
    const auto& m = r->multiblade;
    nlohmann::json flap = nlohmann::json::array(), lag = nlohmann::json::array();
    for (int i = 0; i < 36; ++i) {
      const double psi = i * std::numbers::pi / 18;
      flap.push_back((m[0] + m[1] * std::cos(psi) + m[2] * std::sin(psi)) * kDeg);
      lag.push_back((m[3] + m[4] * std::cos(psi) + m[5] * std::sin(psi)) * kDeg);
    }
    f["rotor_state"] = {
        {"step", r->step},           {"azimuth_deg", std::fmod(r->azimuth * kDeg, 360.0)},
        {"beta0_deg", m[0] * kDeg},  {"beta1c_deg", m[1] * kDeg},
        {"beta1s_deg", m[2] * kDeg}, {"zeta0_deg", m[3] * kDeg},
        {"zeta1c_deg", m[4] * kDeg}, {"zeta1s_deg", m[5] * kDeg},
        {"tip_flap_deg", flap},      {"tip_lag_deg", lag}};
  }
  if (l)
    f["rotor"] = {{"step", l->step},
                  {"thrust_n", l->thrust},
                  {"thrust_kn", l->thrust / 1000},
                  {"torque_nm", l->torque},
                  {"power_kw", l->power / 1000}};
  return f;
}

int run_view(const CommonCli& cli, const ViewOptions& o) {
  FrameStore store;
  int rc = exit_code::kInternal;
  {
    HttpServer http(store, !o.replay_dir.empty());
    if (!o.replay_dir.empty()) {
      http.start(o.http_host, o.http_port);
      rc = replay(o, store);
    } else {
      LiveView live(cli, o, store);
      http.start(o.http_host, o.http_port);
      rc = live.run();
    }
    http.stop();
    arm_exit_watchdog(rc);
  }
  return rc;
}

}  // namespace heliflex::dds
