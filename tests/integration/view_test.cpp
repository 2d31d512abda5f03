// heliflex-view (deploy/README.md "Live view"): the live view follows a run, the page shows the
// run's values (read from its DOM in headless Chromium), a replay plays a recorded run folder
// with its controls, and bad options are refused naming the option.
#include <gtest/gtest.h>
#include <httplib.h>

#include <csignal>
#include <nlohmann/json.hpp>
#include <regex>

#include "run_fixture.hpp"

namespace heliflex::test {
namespace {

using namespace std::chrono_literals;

class View : public RunFixture {
 protected:
  // A Bo 105 run in real time (3 modes, uniform inflow), long enough to be watched.
  std::string scenario(double duration_s) const {
    return "system: bo105\naircraft: bo105.yaml\nflight: {speed_kt: 60}\n"
           "fidelity: {modes_per_dof: 3, elements: 12, modal_damping: 0.05}\n"
           "run: {dt_s: 0.002, duration_s: " +
           std::to_string(duration_s) +
           ", pacing: real_time}\n"
           "controls: {trim: {theta0_deg: 8, theta1s_deg: -2, theta0tr_deg: 6},\n"
           "           inputs: [{control: theta1c, shape: doublet, start_s: 0.5, width_s: 1,\n"
           "                     amplitude_deg: 1}]}\n";
  }
  int port() const { return 18000 + domain_; }
  std::unique_ptr<Process> start_view(std::vector<std::string> extra = {},
                                      const std::string& log_name = "") {
    std::vector<std::string> a{"--http", "127.0.0.1:" + std::to_string(port())};
    a.insert(a.end(), extra.begin(), extra.end());
    return start("view", a, log_name);
  }
  // GET path from the view; null json when it does not answer (yet).
  nlohmann::json get_json(const std::string& path) const {
    httplib::Client c("127.0.0.1", port());
    c.set_connection_timeout(1);
    c.set_read_timeout(2);
    const auto res = c.Get(path.c_str());
    if (!res || res->status != 200) return nullptr;
    return nlohmann::json::parse(res->body, nullptr, false);
  }
  void wait_until_serving() const {
    for (int i = 0; i < 100 && get_json("/state").is_null(); ++i) std::this_thread::sleep_for(50ms);
  }
  // The page after its scripts ran, from headless Chromium; "" without Chromium.
  std::string page_dom() const {
    if (!std::filesystem::exists("/usr/bin/chromium")) return "";
    const auto out = dir_ / "dom.html";
    std::filesystem::remove(out);
    Process chromium("/usr/bin/chromium",
                     {"--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
                      "--user-data-dir=" + (dir_ / "chromium").string(), "--timeout=3000",
                      "--dump-dom", "http://127.0.0.1:" + std::to_string(port()) + "/"},
                     out.string());
    EXPECT_TRUE(chromium.wait_for(60));
    return read_file(out);
  }
  // The data-value of an element that must have one (a failure naming it, and NaN, if not).
  static double dom_number(const std::string& dom, const std::string& id) {
    const auto v = dom_value(dom, id);
    if (!v) ADD_FAILURE() << "the page has no value for #" << id;
    return v.value_or(std::nan(""));
  }
  // data-points of a plot (its number of samples) in a DOM dump.
  static std::optional<int> dom_points(const std::string& dom, const std::string& id) {
    std::smatch m;
    if (!std::regex_search(dom, m, std::regex("id=\"" + id + "\"[^>]*data-points=\"([0-9]+)\"")))
      return std::nullopt;
    return std::stoi(m[1]);
  }
  // data-value of the element with this id in a DOM dump, as text and as a number.
  static std::optional<std::string> dom_text(const std::string& dom, const std::string& id) {
    std::smatch m;
    if (!std::regex_search(dom, m, std::regex("id=\"" + id + "\"[^>]*data-value=\"([^\"]*)\"")))
      return std::nullopt;
    return m[1].str();
  }
  static std::optional<double> dom_value(const std::string& dom, const std::string& id) {
    const auto t = dom_text(dom, id);
    if (!t) return std::nullopt;
    return std::stod(*t);
  }
  // The trim the controls flew about, deg (theta0, theta1s, theta1c, theta0tr): the run's
  // trim_result.csv if it trimmed, else the scenario's controls.trim (scenario() above).
  static std::array<double, 4> trim_deg(const std::filesystem::path& run) {
    if (std::filesystem::exists(run / "trim_result.csv")) {
      std::ifstream in(run / "trim_result.csv");
      std::string line;
      std::getline(in, line);
      std::getline(in, line);
      std::vector<double> v;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
      if (v.size() > 6 && v[0] == 1) return {v[3] * kDeg, v[4] * kDeg, v[5] * kDeg, v[6] * kDeg};
    }
    return {8, -2, 0, 6};
  }
  // deploy/aircraft/bo105.yaml's control travel, centred on the trim: the lateral stick moves
  // theta1c from +7 deg (full left, -1) to -7 deg (full right, +1).
  static double lateral_stick(double theta1c_deg, double trim_theta1c_deg) {
    return -(theta1c_deg - trim_theta1c_deg) / 7.0;
  }
  static constexpr double kDeg = 180 / M_PI;
  // The recorded CSV as rows by step (first column), values by column.
  static std::map<long long, std::vector<double>> rows(const std::filesystem::path& csv) {
    std::map<long long, std::vector<double>> r;
    for (auto& v : csv_numbers(csv)) r[static_cast<long long>(v[0])] = std::move(v);
    return r;
  }
};

// Follows a real-time run: the frames' steps grow, each frame's values are the recorded ones of
// its step (the monitor's CSV, exactly), the page shows them (DOM), and the view is listed as an
// observer of the run. It survives the run's end and stops on SIGTERM with 130.
TEST_F(View, LiveViewFollowsTheRunAndThePageShowsIt) {
  init(216);
  auto view = start_view({"--rate", "20", "--name", "view-test"});
  wait_until_serving();
  ASSERT_FALSE(get_json("/state").is_null()) << log("view");
  const auto sc = write_scenario("live.yaml", scenario(5.0));
  FullRun r = start_all(sc, dir_ / "run");
  std::vector<nlohmann::json> frames;
  std::string dom;
  long long dom_step = -1;
  const auto t0 = std::chrono::steady_clock::now();
  while (!r.supervisor->wait_for(0.1) && std::chrono::steady_clock::now() - t0 < 60s) {
    const auto f = get_json("/state");
    // A frame of the flight has every part the checks below read; one polled before the
    // controls, the trim or the rotor's first samples reached the view (an airframe sample of
    // the trim's may come first) is left out: reading a missing key of a const json is undefined
    // (seen once in a clean-clone CI run, 2026-12-22: a type_error from such a frame).
    const bool whole = f.is_object() && f.contains("airframe") && f.contains("controls") &&
                       f.contains("trim") && f.contains("stick") && f.contains("stick_trim") &&
                       f.contains("rotor") && f.contains("rotor_state") && f.contains("display");
    if (whole) frames.push_back(f);
    if (dom.empty() && frames.size() > 10) dom = page_dom();
  }
  expect_all_exit(r, 0);
  ASSERT_GE(frames.size(), 10u);
  const auto af = rows(dir_ / "run" / "airframe_state.csv");
  const auto ct = rows(dir_ / "run" / "controls.csv");
  const auto rl = rows(dir_ / "run" / "rotor_loads.csv");
  const auto rs = rows(dir_ / "run" / "rotor_state.csv");
  const auto trim = trim_deg(dir_ / "run");
  long long last = -1;
  int distinct = 0;
  for (const auto& f : frames) {
    const long long k = f["airframe"]["step"];
    EXPECT_GE(k, last);
    if (k > last) ++distinct;
    last = k;
    ASSERT_TRUE(af.count(k)) << k;
    const auto& row = af.at(k);  // step,t,x,y,z,u,v,w,p,q,r,...,phi,theta,psi
    EXPECT_EQ(f["airframe"]["u"].get<double>(), row[5]) << k;
    EXPECT_EQ(f["airframe"]["w"].get<double>(), row[7]) << k;
    EXPECT_EQ(f["airframe"]["p"].get<double>(), row[8]) << k;
    EXPECT_EQ(f["airframe"]["phi"].get<double>(), row[15]) << k;
    EXPECT_EQ(f["display"]["altitude_m"].get<double>(), -row[4]) << k;
    EXPECT_NEAR(f["display"]["airspeed_kt"].get<double>(),
                std::sqrt(row[5] * row[5] + row[6] * row[6] + row[7] * row[7]) / 0.514444, 1e-9);
    const long long kc = f["controls"]["step"];
    EXPECT_NEAR(f["controls"]["theta1c_deg"].get<double>(), ct.at(kc)[4] * 180 / M_PI, 1e-12);
    // The trim marks and the stick the blade angles correspond to (no pilot in this run).
    ASSERT_TRUE(f.contains("trim") && f.contains("stick")) << f.dump();
    EXPECT_NEAR(f["trim"]["theta1c_deg"].get<double>(), trim[2], 1e-9);
    EXPECT_NEAR(f["trim"]["theta0_deg"].get<double>(), trim[0], 1e-9);
    EXPECT_EQ(f["stick"]["from"], "blade angles");
    EXPECT_NEAR(f["stick"]["lateral"].get<double>(), lateral_stick(ct.at(kc)[4] * kDeg, trim[2]),
                1e-12);
    EXPECT_NEAR(f["stick_trim"]["lateral"].get<double>(), 0, 1e-12);
    EXPECT_NEAR(f["stick_trim"]["collective"].get<double>(), 0.5, 1e-12);
    const long long kl = f["rotor"]["step"];
    EXPECT_EQ(f["rotor"]["thrust_n"].get<double>(), rl.at(kl)[14]);
    const long long ks = f["rotor_state"]["step"];
    EXPECT_NEAR(f["rotor_state"]["beta0_deg"].get<double>(), rs.at(ks)[4] * 180 / M_PI, 1e-12);
    // Running, with the real-time margin; or, polled after the run's summary, its status.
    if (f["status"] == "running")
      EXPECT_TRUE(f.contains("real_time_margin_s"));
    else
      EXPECT_EQ(f["status"], "ok");
  }
  EXPECT_GE(distinct, 10) << "the view did not follow the run";
  // Server-sent events: frames as they come, in step order.
  {
    httplib::Client c("127.0.0.1", port());
    c.set_read_timeout(3);
    std::string body;
    c.Get("/events", [&](const char* data, std::size_t n) {
      body.append(data, n);
      const auto at = body.find("data: ");  // one whole frame is enough
      return at == std::string::npos || body.find("\n\n", at) == std::string::npos;
    });
    const auto at = body.find("data: ");
    ASSERT_NE(at, std::string::npos) << body;
    const auto end = body.find("\n\n", at);
    const auto ev = nlohmann::json::parse(body.substr(at + 6, end - at - 6), nullptr, false);
    ASSERT_TRUE(ev.is_object()) << body;
    // The newest state the writers sent the view: the run's end, less at most one display
    // period of wall time (the writers decimate for the view: 1/20 s, 25 steps of this run in
    // real time; more when a loaded machine lets it fall behind and it catches up: 250 allowed),
    // and never older than a frame polled before.
    const long long end_step = ev["airframe"]["step"];
    EXPECT_LE(end_step, af.rbegin()->first);
    EXPECT_GE(end_step, af.rbegin()->first - 250);
    EXPECT_GE(end_step, last);
  }
  // After the run the view still serves its end.
  const auto end = get_json("/state");
  ASSERT_TRUE(end.is_object()) << end.dump();
  EXPECT_EQ(end["status"], "ok");
  // The page: what Chromium rendered at some step is that step's recording.
  if (dom.empty()) {
    std::printf("no /usr/bin/chromium: the page's DOM is not checked\n");
  } else {
    const auto s = dom_value(dom, "step");
    ASSERT_TRUE(s) << dom.substr(0, 2000);
    dom_step = static_cast<long long>(*s);
    ASSERT_TRUE(af.count(dom_step));
    const auto& row = af.at(dom_step);
    EXPECT_NEAR(dom_number(dom, "altitude"), -row[4], 1e-9);
    EXPECT_NEAR(dom_number(dom, "roll"), row[15] * 180 / M_PI, 1e-9);
    EXPECT_NEAR(dom_number(dom, "airspeed"),
                std::sqrt(row[5] * row[5] + row[6] * row[6] + row[7] * row[7]) / 0.514444, 1e-9);
    // The run's status as the page showed it: running, or ok when Chromium (slow to start on
    // a loaded machine) rendered the page after the run's end, which it then shows.
    const auto status = dom_text(dom, "status");
    ASSERT_TRUE(status) << "the page shows no status";
    std::printf("the page showed step %lld, status %s\n", dom_step, status->c_str());
    if (*status != "running") {
      EXPECT_EQ(*status, "ok");
      EXPECT_GE(dom_step, af.rbegin()->first - 250) << "an old step, and the run not running";
    }
    EXPECT_NE(dom.find(">rotor<"), std::string::npos);    // the services table
    EXPECT_NE(dom.find(">RUNNING<"), std::string::npos);  // the events: the services started
    EXPECT_NEAR(dom_number(dom, "trim_theta1c"), trim[2], 1e-9);
    // The plots (uPlot, from npm) were drawn with the run's history.
    EXPECT_NE(dom.find("class=\"uplot"), std::string::npos);
    const auto points = dom_points(dom, "plot_p");
    ASSERT_TRUE(points) << "no body-rate plot";
    EXPECT_GT(*points, 5);
  }
  // Listed among the run's observers.
  const auto rep = nlohmann::json::parse(read_file(dir_ / "run" / "report.json"));
  bool listed = false;
  for (const auto& o : rep["observers"]) listed = listed || o["name"] == "view-test";
  EXPECT_TRUE(listed) << rep["observers"];
  view->signal(SIGTERM);
  ASSERT_TRUE(view->wait_for(5));
  EXPECT_EQ(*view->exit_code(), 130);
}

// --replay RUN_FOLDER: plays the recording at --speed, pauses and seeks through /control, and
// the page shows the replayed step's values; a live view refuses /control.
TEST_F(View, ReplayPlaysARecordedRun) {
  init(217);
  const auto sc = write_scenario("fast.yaml", scenario(1.0));
  run_sim(sc, "sim");
  auto view = start_view({"--replay", (dir_ / "sim").string(), "--speed", "0.5"});
  wait_until_serving();
  const auto af = rows(dir_ / "sim" / "airframe_state.csv");
  std::this_thread::sleep_for(600ms);
  const auto a = get_json("/state");
  ASSERT_FALSE(a.is_null()) << log("view");
  EXPECT_EQ(a["source"], "replay");
  const long long ka = a["step"];
  EXPECT_GT(ka, 50);  // about 0.6 s x 0.5 / 2 ms = 150 steps
  EXPECT_LT(ka, 300);
  EXPECT_EQ(a["airframe"]["u"].get<double>(), af.at(ka)[5]);
  httplib::Client c("127.0.0.1", port());
  ASSERT_TRUE(c.Get("/control?play=0"));
  ASSERT_TRUE(c.Get("/control?seek=400"));
  std::this_thread::sleep_for(300ms);
  const auto b = get_json("/state");
  EXPECT_EQ(b["step"], 400);
  EXPECT_EQ(b["status"], "paused");
  EXPECT_EQ(b["airframe"]["p"].get<double>(), af.at(400)[8]);
  // The tip flap angle over the azimuth is the first-harmonic sum of the multiblade coordinates.
  const auto rsr = rows(dir_ / "sim" / "rotor_state.csv").at(400);
  const auto& flap = b["rotor_state"]["tip_flap_deg"];
  ASSERT_EQ(flap.size(), 36u);
  EXPECT_NEAR(flap[9].get<double>(), (rsr[4] + rsr[6]) * 180 / M_PI, 1e-9);   // psi 90 deg
  EXPECT_NEAR(flap[18].get<double>(), (rsr[4] - rsr[5]) * 180 / M_PI, 1e-9);  // psi 180 deg
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(get_json("/state")["step"], 400);  // paused
  // Sought: the plots' history is the recording's 20 s before the step, at the display rate.
  const auto h = get_json("/history");
  ASSERT_TRUE(h.is_object());
  ASSERT_GT(h["t"].size(), 10u) << h.dump();
  EXPECT_DOUBLE_EQ(h["t"].back().get<double>(), af.at(400)[1]);
  EXPECT_DOUBLE_EQ(h["t"].front().get<double>(), af.at(0)[1]);  // 0.8 s: all of it from step 0
  EXPECT_DOUBLE_EQ(h["p"].back().get<double>(), af.at(400)[8] * kDeg);
  // The list of plotted values comes with them: a column for each, each found in the frame.
  ASSERT_TRUE(h["columns"].is_array());
  EXPECT_EQ(h["columns"][0], nlohmann::json::array({"t", "", "t"}));
  const auto frame = get_json("/state");
  for (const auto& col : h["columns"]) {
    const std::string name = col[0], section = col[1], key = col[2];
    EXPECT_EQ(h[name].size(), h["t"].size()) << name;
    const auto& from = section.empty() ? frame : frame[section];
    EXPECT_TRUE(from.contains(key)) << name << ": the frame has no " << section << "." << key;
  }
  // Stick positions and trim marks from the run folder's scenario.yaml and aircraft file.
  const auto trim = trim_deg(dir_ / "sim");
  const auto ct = rows(dir_ / "sim" / "controls.csv");  // step,t,theta0,theta1s,theta1c,...
  EXPECT_NEAR(b["trim"]["theta1c_deg"].get<double>(), trim[2], 1e-9);
  EXPECT_NEAR(b["stick"]["lateral"].get<double>(), lateral_stick(ct.at(400)[4] * kDeg, trim[2]),
              1e-12);
  // The plotting library is served from the binary, with its licence.
  const auto lib = c.Get("/lib/uPlot.iife.min.js");
  ASSERT_TRUE(lib);
  EXPECT_EQ(lib->status, 200);
  EXPECT_NE(lib->body.find("uPlot"), std::string::npos);
  const auto licence = c.Get("/lib/uPlot.LICENSE");
  ASSERT_TRUE(licence);
  EXPECT_NE(licence->body.find("MIT"), std::string::npos);
  const auto bad = c.Get("/control?speed=1000");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  const std::string dom = page_dom();
  if (!dom.empty()) {
    EXPECT_EQ(dom_value(dom, "step"), 400.0);
    EXPECT_NEAR(dom_number(dom, "p"), af.at(400)[8] * 180 / M_PI, 1e-9);
    const auto rs = rows(dir_ / "sim" / "rotor_state.csv");  // step,t,azimuth,omega,beta0,...
    EXPECT_NEAR(dom_number(dom, "beta0"), rs.at(400)[4] * 180 / M_PI, 1e-9);
    EXPECT_NEAR(dom_number(dom, "beta1c"), rs.at(400)[5] * 180 / M_PI, 1e-9);
    EXPECT_NE(dom.find(">paused<"), std::string::npos);
    EXPECT_NEAR(dom_number(dom, "stick_lateral"), lateral_stick(ct.at(400)[4] * kDeg, trim[2]),
                1e-12);
    EXPECT_NEAR(dom_number(dom, "trim_theta0"), trim[0], 1e-9);
    EXPECT_EQ(dom_points(dom, "plot_p"), static_cast<int>(h["t"].size()));
  }
  view->signal(SIGTERM);
  ASSERT_TRUE(view->wait_for(5));
  EXPECT_EQ(*view->exit_code(), 130);
}

// An HDF5 recording (heliflex-sim --format hdf5) replays as its CSV twin: the same values.
TEST_F(View, ReplayReadsAnHdf5Recording) {
  init(219);
  const auto sc = write_scenario("fast.yaml", scenario(0.4));
  run_sim(sc, "csv");
  Process sim(bin("heliflex-sim"),
              {"--scenario", sc.string(), "--out", (dir_ / "h5").string(), "--format", "hdf5"},
              (dir_ / "h5.log").string());
  ASSERT_TRUE(sim.wait_for(kProcessDeadline));
  ASSERT_EQ(*sim.exit_code(), 0);
  ASSERT_FALSE(std::filesystem::exists(dir_ / "h5" / "airframe_state.csv"));
  auto view = start_view({"--replay", (dir_ / "h5").string()});
  wait_until_serving();
  httplib::Client c("127.0.0.1", port());
  ASSERT_TRUE(c.Get("/control?play=0"));
  ASSERT_TRUE(c.Get("/control?seek=150"));
  std::this_thread::sleep_for(300ms);
  const auto f = get_json("/state");
  ASSERT_FALSE(f.is_null()) << log("view");
  EXPECT_EQ(f["step"], 150);
  const auto af = rows(dir_ / "csv" / "airframe_state.csv");
  const auto rs = rows(dir_ / "csv" / "rotor_state.csv");
  EXPECT_EQ(f["airframe"]["u"].get<double>(), af.at(150)[5]);
  EXPECT_EQ(f["airframe"]["phi"].get<double>(), af.at(150)[15]);
  EXPECT_NEAR(f["rotor_state"]["beta0_deg"].get<double>(), rs.at(150)[4] * 180 / M_PI, 1e-12);
  view->signal(SIGTERM);
  ASSERT_TRUE(view->wait_for(5));
  EXPECT_EQ(*view->exit_code(), 130);
  EXPECT_NE(log("view").find("replaying the HDF5 recording"), std::string::npos);
}

// A live pilot (heliflex-stick's script over PilotInput) is shown as it is while its input is
// fresh, with or without a run; a second after the stick stops, no stick is shown.
TEST_F(View, LiveViewShowsThePilotsStick) {
  init(221);
  auto view = start_view({"--rate", "20"});
  wait_until_serving();
  const auto script = write_scenario("pilot.csv",
                                     "t_s,collective,longitudinal,lateral,pedals,trim_release,"
                                     "scas_on\n0,0.7,-0.2,0.4,0.1,0,0\n");
  auto stick = start("stick", {"--script", script.string(), "--source", "view-test-pilot",
                               "--duration-s", "3", "--wait-reader-s", "10"});
  nlohmann::json seen;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 10s) {
    const auto f = get_json("/state");
    if (!f.is_null() && f.contains("stick")) {
      seen = f;
      break;
    }
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_FALSE(seen.is_null()) << log("view") << log("stick");
  EXPECT_EQ(seen["stick"]["from"], "pilot");
  EXPECT_EQ(seen["stick"]["collective"].get<double>(), 0.7);
  EXPECT_EQ(seen["stick"]["longitudinal"].get<double>(), -0.2);
  EXPECT_EQ(seen["stick"]["lateral"].get<double>(), 0.4);
  EXPECT_EQ(seen["stick"]["pedals"].get<double>(), 0.1);
  ASSERT_TRUE(stick->wait_for(15));
  std::this_thread::sleep_for(1500ms);
  EXPECT_FALSE(get_json("/state").contains("stick")) << "a stopped stick is still shown";
  view->signal(SIGTERM);
  ASSERT_TRUE(view->wait_for(5));
}

// Bad options exit 2 naming the option; a live view's /control is refused (read-only).
TEST_F(View, BadOptionsAreRefusedAndALiveViewIsReadOnly) {
  init(218);
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--http", "127.0.0.1"},
                                              {"--http", "127.0.0.1:70000"},
                                              {"--rate", "0"},
                                              {"--replay", (dir_ / "nowhere").string()},
                                              {"--name", "a b"}}) {
    auto p = start("view", bad, "bad");
    ASSERT_TRUE(p->wait_for(10));
    EXPECT_EQ(*p->exit_code(), 2) << bad[0] << " " << bad[1];
    EXPECT_NE(log("bad").find(bad[0]), std::string::npos) << log("bad");
    std::filesystem::remove(dir_ / "bad.log");
  }
  auto view = start_view();
  wait_until_serving();
  httplib::Client c("127.0.0.1", port());
  const auto res = c.Get("/control?play=0");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 403);
  // The port taken: refused naming --http.
  auto second = start_view({}, "second");
  ASSERT_TRUE(second->wait_for(10));
  EXPECT_EQ(*second->exit_code(), 2);
  EXPECT_NE(log("second").find("--http"), std::string::npos) << log("second");
  view->signal(SIGTERM);
  ASSERT_TRUE(view->wait_for(5));
}

}  // namespace
}  // namespace heliflex::test
