#include "systems/review/review_server.hpp"

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "components/catalog.hpp"
#include "engine/entity_json.hpp"
#include "engine/entity_record.hpp"
#include "engine/query.hpp"
#include "engine/store/review_shards.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/render/previews.hpp"
#include "systems/review/review_page.hpp"

// Last: httplib.h pulls in OpenSSL headers whose macros break Eigen's headers after them.
#include "systems/review/guarded_http_server.hpp"

namespace freehoi {

namespace {

// Arrays longer than this are summarised ("[3000 values]") in the sample's JSON: the page
// shows captions, metrics and reasons, not point clouds.
constexpr std::size_t kMaxArray = 32;

nlohmann::json prune(const nlohmann::json& j) {
  if (j.is_array() && j.size() > kMaxArray) return "[" + std::to_string(j.size()) + " values]";
  if (j.is_object() || j.is_array()) {
    nlohmann::json out = j;
    for (auto& [k, v] : out.items()) v = prune(v);
    return out;
  }
  return j;
}

bool parse_id(const std::string& text, EntityId* id) {
  if (text.empty() || text.size() > 20) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  try {
    *id = std::stoull(text);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

void send_json(httplib::Response& res, const nlohmann::json& j, int status = 200) {
  res.status = status;
  res.set_content(j.dump(), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& what) {
  send_json(res, {{"error", what}}, status);
}

// An entity id the store does not hold: answered 404.
struct NotInStore : std::runtime_error {
  explicit NotInStore(EntityId id)
      : std::runtime_error("entity " + std::to_string(id) + " is not in the store") {}
};

ListenerLimits listener_limits(const ReviewServerOptions& o) {
  ListenerLimits l;
  l.max_connections = o.max_connections;
  l.request_seconds = o.request_seconds;
  return l;
}

}  // namespace

struct ReviewServer::Impl {
  std::string dir;
  ReviewServerOptions options;
  std::string token;
  GuardedHttpServer http;
  int port = 0;

  std::mutex mutex;  // guards everything below (httplib serves on a thread pool)
  StoreReader reader;
  std::unordered_map<EntityId, ReviewDecision> reviews;  // the store's, and this run's
  std::unordered_map<EntityId, std::string> keys;        // source keys, read once
  std::map<EntityId, std::string> render_cache;          // PNG bytes

  Impl(const std::string& d, const ReviewServerOptions& o)
      : dir(d), options(o), http(listener_limits(o)), reader(d, component_catalog()) {
    token = options.token.empty() ? random_hex_token() : options.token;
    reviews = read_reviews(dir);
    reader.for_each_index_row([&](EntityId id, const std::string& key) { keys[id] = key; });
  }

  bool authorised(const httplib::Request& req, bool post) const {
    if (!req.has_param("token") || req.get_param_value("token") != token) return false;
    return !post || req.get_header_value("X-Freehoi-Token") == token;
  }

  nlohmann::json samples(const std::string& where) {
    std::lock_guard lock(mutex);
    // The verdicts come from memory (they are this server's to write), not from re-reading
    // every review shard per request.
    IndexTable index = reader.load_index(kIndexAll & ~kIndexReview);
    index.review.assign(index.size(), 0);
    for (std::size_t i = 0; i < index.size(); ++i)
      if (auto it = reviews.find(index.entity_id[i]); it != reviews.end())
        index.review[i] = static_cast<std::uint8_t>(it->second.verdict);
    std::vector<std::uint8_t> mask(index.size(), 1);
    if (!where.empty()) mask = Query(where, component_catalog()).evaluate(index);
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t i = 0; i < index.size(); ++i) {
      if (!mask[i]) continue;
      const EntityId id = index.entity_id[i];
      nlohmann::json s{{"id", std::to_string(id)},
                       {"key", keys.at(id)},
                       {"status", index.status[i] ? "failed" : "ok"},
                       {"review", "none"},
                       {"note", ""}};
      if (auto it = reviews.find(id); it != reviews.end()) {
        s["review"] = review_verdict_name(it->second.verdict);
        s["note"] = it->second.note;
      }
      out.push_back(std::move(s));
    }
    return out;
  }

  nlohmann::json sample(EntityId id) {
    std::lock_guard lock(mutex);
    if (!reader.contains(id)) throw NotInStore(id);
    EntityRecord rec;
    reader.read(id, rec);
    nlohmann::json j{{"id", std::to_string(id)},
                     {"components", prune(entity_to_json(rec, component_catalog()))}};
    const auto it = reviews.find(id);
    j["review"] = it == reviews.end() ? "none" : review_verdict_name(it->second.verdict);
    j["note"] = it == reviews.end() ? "" : it->second.note;
    return j;
  }

  std::string render(EntityId id) {
    std::unique_lock lock(mutex);
    if (auto it = render_cache.find(id); it != render_cache.end()) return it->second;
    if (!reader.contains(id)) throw NotInStore(id);
    EntityRecord rec;
    reader.read(id, rec);
    lock.unlock();  // rendering is the slow part; the record is this thread's own
    const cv::Mat image = render_entity(rec, options.view_size_px);
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", image, png)) throw std::runtime_error("PNG encoding failed");
    std::string bytes(png.begin(), png.end());
    lock.lock();
    render_cache.emplace(id, bytes);
    return bytes;
  }

  nlohmann::json decide(const nlohmann::json& body) {
    EntityId id = kNullEntity;
    if (!body.is_object() || !body.contains("id") || !body["id"].is_string() ||
        !parse_id(body["id"].get<std::string>(), &id))
      throw std::invalid_argument("\"id\" must be an entity id as a string of digits");
    ReviewDecision d;
    d.id = id;
    d.verdict = parse_review_verdict(body.value("verdict", std::string("none")));
    if (body.contains("note") && !body["note"].is_string())
      throw std::invalid_argument("\"note\" must be a string");
    d.note = body.value("note", std::string());
    if (d.note.size() > options.max_note_bytes)
      throw std::invalid_argument("\"note\" is " + std::to_string(d.note.size()) +
                                  " bytes, more than the " +
                                  std::to_string(options.max_note_bytes) + " a note may have");
    d.time_unix_s = std::chrono::duration_cast<std::chrono::seconds>(
                        std::chrono::system_clock::now().time_since_epoch())
                        .count();
    std::lock_guard lock(mutex);
    if (!reader.contains(id)) throw NotInStore(id);
    const std::string shard = append_review_shard(dir, {d});
    reviews[id] = d;
    return {{"id", std::to_string(id)},
            {"review", review_verdict_name(d.verdict)},
            {"note", d.note},
            {"shard", shard}};
  }

  void routes() {
    // Every request: the token first.
    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (authorised(req, req.method == "POST")) return httplib::Server::HandlerResponse::Unhandled;
      send_error(res, 403, "missing or wrong token (use the URL freehoi review printed)");
      return httplib::Server::HandlerResponse::Handled;
    });
    http.Get("/", [](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-store");
      res.set_header("Referrer-Policy", "no-referrer");  // keeps the token out of Referer
      res.set_content(review_page_html(), "text/html; charset=utf-8");
    });
    http.Get("/api/samples", [this](const httplib::Request& req, httplib::Response& res) {
      try {
        send_json(res, samples(req.has_param("where") ? req.get_param_value("where") : ""));
      } catch (const QueryError& e) {
        send_error(res, 400, e.what());
      }
    });
    http.Get(R"(/api/sample/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
      EntityId id = 0;
      if (!parse_id(req.matches[1], &id)) return send_error(res, 400, "bad entity id");
      send_json(res, sample(id));
    });
    http.Get(R"(/api/render/(\d+)\.png)",
             [this](const httplib::Request& req, httplib::Response& res) {
               EntityId id = 0;
               if (!parse_id(req.matches[1], &id)) return send_error(res, 400, "bad entity id");
               res.set_content(render(id), "image/png");
             });
    http.Post("/api/decide", [this](const httplib::Request& req, httplib::Response& res) {
      nlohmann::json body;
      try {
        body = nlohmann::json::parse(req.body);
      } catch (const nlohmann::json::exception& e) {
        return send_error(res, 400, std::string("the body is not JSON: ") + e.what());
      }
      try {
        send_json(res, decide(body));
      } catch (const std::invalid_argument& e) {
        send_error(res, 400, e.what());
      }
    });
    // Store errors, a sample that cannot be rendered: the message, as JSON, never a crash.
    http.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
          try {
            std::rethrow_exception(ep);
          } catch (const NotInStore& e) {
            send_error(res, 404, e.what());
          } catch (const std::exception& e) {
            send_error(res, 500, e.what());
          } catch (...) {
            send_error(res, 500, "unknown error");
          }
        });
  }
};

ReviewServer::ReviewServer(const std::string& store_dir, const ReviewServerOptions& options)
    : impl_(std::make_unique<Impl>(store_dir, options)) {
  impl_->routes();
  impl_->http.set_payload_max_length(options.max_body_bytes);
  try {
    impl_->port = impl_->http.bind_and_listen(options.host, options.port);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("review: ") + e.what());
  }
}

ReviewServer::~ReviewServer() = default;

int ReviewServer::port() const { return impl_->port; }
const std::string& ReviewServer::token() const { return impl_->token; }
bool ReviewServer::exposed() const { return !impl_->http.loopback_only(); }
std::string ReviewServer::url() const {
  const std::string& host = impl_->options.host;
  const bool ipv6 = host.find(':') != std::string::npos;
  return "http://" + (ipv6 ? "[" + host + "]" : host) + ":" + std::to_string(impl_->port) +
         "/?token=" + impl_->token;
}
void ReviewServer::run() { impl_->http.serve(); }
void ReviewServer::stop() { impl_->http.stop_serving(); }

}  // namespace freehoi
