#include "systems/hand/mediapipe_hands.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "systems/data/data_dir.hpp"

// Last: httplib.h pulls in OpenSSL headers whose macros break Eigen's headers after them.
#include "systems/review/guarded_http_server.hpp"

extern char** environ;

namespace freehoi {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

std::string content_type(const std::string& name) {
  const std::string ext = fs::path(name).extension().string();
  if (ext == ".js") return "application/javascript";
  if (ext == ".wasm") return "application/wasm";
  if (ext == ".png") return "image/png";
  return "application/octet-stream";
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string tail_of_file(const std::string& path, std::size_t n) {
  const std::string s = read_file(path);
  return s.size() > n ? "..." + s.substr(s.size() - n) : s;
}

}  // namespace

std::string mediapipe_hands_page() {
  // The page: the model once, then a loop asking the server for work (/next long-polls).
  // Landmarks are normalised to the image's corners; the server converts to pixel centres.
  return R"HTML(<!doctype html>
<html><head><meta charset="utf-8"><title>freehoi: MediaPipe Hands</title></head><body>
<script>
const token = new URLSearchParams(location.search).get('token');
const url = p => p + (p.includes('?') ? '&' : '?') + 'token=' + token;
const post = (p, body) => fetch(url(p), {method: 'POST', body,
                                         headers: {'X-Freehoi-Token': token}});
function load(src) {
  return new Promise((ok, bad) => {
    const s = document.createElement('script');
    s.src = url(src); s.onload = ok; s.onerror = () => bad(new Error('cannot load ' + src));
    document.head.appendChild(s);
  });
}
async function main() {
  const options = await (await fetch(url('/options'))).json();
  await load('/mp/hands.js');
  const hands = new Hands({locateFile: f => url('/mp/' + f)});
  hands.setOptions(options);
  let last = null;
  hands.onResults(r => { last = r; });
  await hands.initialize();
  await post('/ready', '');
  const canvas = document.createElement('canvas');
  const g = canvas.getContext('2d');
  for (;;) {
    const job = await (await fetch(url('/next'))).json();
    if (job.stop) return;
    if (job.id < 0) continue;
    const out = [];
    for (let i = 0; i < job.frames; ++i) {
      const im = new Image();
      im.src = url('/frame/' + job.id + '/' + i + '.png');
      await im.decode();
      canvas.width = im.width; canvas.height = im.height;
      g.drawImage(im, 0, 0);
      last = null;
      await hands.send({image: canvas});
      const lms = (last && last.multiHandLandmarks) || [];
      out.push(lms.map((lm, k) => ({
        score: last.multiHandedness[k].score, label: last.multiHandedness[k].label,
        points: lm.map(p => [p.x, p.y])})));
    }
    await post('/result/' + job.id, JSON.stringify({width: canvas.width,
                                                      height: canvas.height, frames: out}));
  }
}
main().catch(e => post('/error', String((e && e.stack) || e)));
</script></body></html>
)HTML";
}

struct MediapipeHands::Impl {
  MediapipeHandsSettings set;
  std::string package_dir, token = random_hex_token();
  std::vector<std::string> files;  // the package's file names, the only files served

  std::mutex call_mutex;  // detect() calls take turns

  std::mutex m;  // guards what follows
  std::condition_variable changed;
  bool started = false, ready = false, stopping = false;
  std::string start_error;  // why the browser could not start: every later call says it too
  int job_id = 0, job_frames = 0;
  bool job_sent = true, have_result = false;
  std::vector<std::vector<unsigned char>> pngs;
  std::string result, page_error;

  std::unique_ptr<GuardedHttpServer> http;
  std::thread server;
  pid_t chromium = -1;
  std::string profile_dir, log_file;

  void routes() {
    http->set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      const bool ok = req.has_param("token") && req.get_param_value("token") == token &&
                      (req.method != "POST" || req.get_header_value("X-Freehoi-Token") == token);
      if (ok) return httplib::Server::HandlerResponse::Unhandled;
      res.status = 403;
      return httplib::Server::HandlerResponse::Handled;
    });
    http->Get("/", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(mediapipe_hands_page(), "text/html");
    });
    http->Get("/options", [this](const httplib::Request&, httplib::Response& res) {
      const nlohmann::json o = {{"maxNumHands", set.max_hands},
                                {"modelComplexity", set.model_complexity},
                                {"minDetectionConfidence", set.min_detection_confidence},
                                {"minTrackingConfidence", set.min_detection_confidence},
                                {"staticImageMode", true}};
      res.set_content(o.dump(), "application/json");
    });
    http->Get(
        R"(/mp/([A-Za-z0-9_.\-]+))", [this](const httplib::Request& req, httplib::Response& res) {
          const std::string name = req.matches[1];
          if (std::find(files.begin(), files.end(), name) == files.end()) {
            res.status = 404;
            return;
          }
          res.set_content(read_file((fs::path(package_dir) / name).string()), content_type(name));
        });
    http->Get("/next", [this](const httplib::Request&, httplib::Response& res) {
      std::unique_lock lock(m);
      changed.wait_for(lock, std::chrono::seconds(5), [&] { return stopping || !job_sent; });
      nlohmann::json j = {{"id", -1}};
      if (stopping) {
        j = {{"stop", true}};
      } else if (!job_sent) {
        j = {{"id", job_id}, {"frames", job_frames}};
        job_sent = true;
      }
      res.set_content(j.dump(), "application/json");
    });
    http->Get(R"(/frame/(\d+)/(\d+)\.png)",
              [this](const httplib::Request& req, httplib::Response& res) {
                std::lock_guard lock(m);
                const int id = std::stoi(req.matches[1]);
                const std::size_t i = std::stoul(req.matches[2]);
                if (id != job_id || i >= pngs.size()) {
                  res.status = 404;
                  return;
                }
                res.set_content(std::string(pngs[i].begin(), pngs[i].end()), "image/png");
              });
    http->Post("/ready", [this](const httplib::Request&, httplib::Response&) {
      std::lock_guard lock(m);
      ready = true;
      changed.notify_all();
    });
    http->Post(R"(/result/(\d+))", [this](const httplib::Request& req, httplib::Response&) {
      std::lock_guard lock(m);
      if (std::stoi(req.matches[1]) != job_id) return;
      result = req.body;
      have_result = true;
      changed.notify_all();
    });
    http->Post("/error", [this](const httplib::Request& req, httplib::Response&) {
      std::lock_guard lock(m);
      page_error = req.body.empty() ? "an error without a message" : req.body;
      changed.notify_all();
    });
  }

  // The server, then the browser on its page. Under call_mutex.
  void start() {
    http = std::make_unique<GuardedHttpServer>(ListenerLimits{});
    http->set_payload_max_length(16 << 20);
    routes();
    const int port = http->bind_and_listen("127.0.0.1", 0);
    server = std::thread([this] { http->serve(); });
    char tmpl[] = "/tmp/freehoi-mediapipe-XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error("MediaPipe Hands: cannot make a browser profile");
    profile_dir = tmpl;
    log_file = profile_dir + "/chromium.log";
    const std::string page = "http://127.0.0.1:" + std::to_string(port) + "/?token=" + token;
    // WebGL on SwiftShader (the model's image input is a GL texture; there is no GPU here).
    std::vector<std::string> args = {set.chromium,
                                     "--headless",
                                     "--no-sandbox",  // root in a container has no user namespace
                                     "--no-first-run",
                                     "--use-angle=swiftshader",
                                     "--enable-unsafe-swiftshader",
                                     "--user-data-dir=" + profile_dir,
                                     page};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, log_file.c_str(), O_WRONLY | O_CREAT, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const int rc =
        posix_spawnp(&chromium, set.chromium.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
      chromium = -1;
      throw std::runtime_error("MediaPipe Hands: cannot start " + set.chromium + ": " +
                               std::strerror(rc));
    }
    started = true;
  }

  // Why the browser can no longer answer, or "" while it can.
  std::string browser_gone() {
    if (chromium < 0) return "the browser is not running";
    int status = 0;
    if (waitpid(chromium, &status, WNOHANG) == chromium) {
      chromium = -1;
      return set.chromium + " exited (status " + std::to_string(status) +
             "); its log: " + tail_of_file(log_file, 800);
    }
    return "";
  }

  void stop() {
    {
      std::lock_guard lock(m);
      stopping = true;
      changed.notify_all();
    }
    if (chromium > 0) {
      kill(chromium, SIGTERM);
      int status = 0;
      for (int i = 0; i < 30 && waitpid(chromium, &status, WNOHANG) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (waitpid(chromium, &status, WNOHANG) == 0) {
        kill(chromium, SIGKILL);
        waitpid(chromium, &status, 0);
      }
      chromium = -1;
    }
    if (http) http->stop_serving();
    if (server.joinable()) server.join();
    if (!profile_dir.empty()) {
      std::error_code ec;
      fs::remove_all(profile_dir, ec);
    }
  }
};

MediapipeHands::MediapipeHands(const MediapipeHandsSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  impl_->set = settings;
  impl_->package_dir =
      settings.package_dir.empty() ? data_path("open/mediapipe-hands") : settings.package_dir;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(impl_->package_dir, ec))
    if (e.is_regular_file()) impl_->files.push_back(e.path().filename().string());
  if (std::find(impl_->files.begin(), impl_->files.end(), "hands.js") == impl_->files.end())
    throw std::runtime_error("MediaPipe Hands: " + impl_->package_dir +
                             " has no hands.js (the npm package @mediapipe/hands; "
                             "scripts/fetch-data puts it in data/open/mediapipe-hands)");
  if (settings.model_complexity != 0 && settings.model_complexity != 1)
    throw std::invalid_argument("MediaPipe Hands: model_complexity is 0 or 1, not " +
                                std::to_string(settings.model_complexity));
}

MediapipeHands::~MediapipeHands() { impl_->stop(); }

std::vector<std::vector<DetectedHand>> MediapipeHands::detect(const std::vector<cv::Mat>& images) {
  Impl& d = *impl_;
  std::lock_guard turn(d.call_mutex);
  if (images.empty()) return {};
  std::vector<std::vector<unsigned char>> pngs(images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (images[i].empty() || images[i].type() != CV_8UC3)
      throw std::invalid_argument("MediaPipe Hands: image " + std::to_string(i) +
                                  " is not a BGR image (CV_8UC3)");
    cv::imencode(".png", images[i], pngs[i]);
  }
  if (!d.start_error.empty()) throw std::runtime_error(d.start_error);
  if (!d.started) {
    try {
      d.start();
    } catch (const std::exception& e) {
      d.start_error = e.what();  // the server stays up until the destructor stops it
      throw;
    }
  }
  {
    std::lock_guard lock(d.m);
    ++d.job_id;
    d.job_frames = static_cast<int>(images.size());
    d.pngs = std::move(pngs);
    d.job_sent = false;
    d.have_result = false;
    d.changed.notify_all();
  }
  const auto start = Clock::now();
  std::unique_lock lock(d.m);
  for (;;) {
    if (d.have_result || !d.page_error.empty()) break;
    const double allowed = (d.ready ? 0 : d.set.start_seconds) +
                           d.set.frame_seconds * static_cast<double>(images.size());
    if (std::chrono::duration<double>(Clock::now() - start).count() > allowed)
      throw std::runtime_error("MediaPipe Hands: no answer from " + d.set.chromium + " in " +
                               std::to_string(static_cast<int>(allowed)) +
                               " s; its log: " + tail_of_file(d.log_file, 800));
    d.changed.wait_for(lock, std::chrono::milliseconds(500));
    if (d.have_result || !d.page_error.empty()) break;
    if (const std::string gone = d.browser_gone(); !gone.empty())
      throw std::runtime_error("MediaPipe Hands: " + gone);
  }
  if (!d.page_error.empty())
    throw std::runtime_error("MediaPipe Hands: the page failed: " + d.page_error.substr(0, 800));
  const nlohmann::json j = nlohmann::json::parse(d.result, nullptr, false);
  if (j.is_discarded() || !j.contains("frames") || j["frames"].size() != images.size())
    throw std::runtime_error("MediaPipe Hands: the page's answer is not one list per image");
  std::vector<std::vector<DetectedHand>> out(images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    const double W = images[i].cols, H = images[i].rows;
    for (const auto& h : j["frames"][i]) {
      DetectedHand hand;
      hand.score = h.value("score", 0.0);
      hand.right = h.value("label", std::string()) == "Left";  // mirrored labels (see header)
      const auto& pts = h.at("points");
      if (pts.size() != 21) continue;
      for (int k = 0; k < 21; ++k) {
        hand.keypoints(k, 0) = pts[k][0].get<double>() * W - 0.5;
        hand.keypoints(k, 1) = pts[k][1].get<double>() * H - 0.5;
      }
      out[i].push_back(hand);
    }
    std::sort(out[i].begin(), out[i].end(),
              [](const DetectedHand& a, const DetectedHand& b) { return a.score > b.score; });
  }
  return out;
}

std::optional<HandObservation> MediapipeHands::hand_to_fit(const std::vector<DetectedHand>& hands) {
  if (hands.empty()) return std::nullopt;
  const auto right = std::find_if(hands.begin(), hands.end(),  // most confident first
                                  [](const DetectedHand& h) { return h.right; });
  const DetectedHand& h = right != hands.end() ? *right : hands.front();
  HandObservation obs;
  obs.keypoints = h.keypoints;
  obs.confidence.fill(h.score);
  return obs;
}

}  // namespace freehoi
