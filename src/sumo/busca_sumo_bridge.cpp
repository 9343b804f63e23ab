/* busca_sumo_bridge.cpp - the C interface of busca_sumo.h over libsumo, or
 * over libtraci when compiled with BUSCA_SUMO_TRACI.
 *
 * Invariants: every extern "C" function is noexcept and runs its body inside
 * guarded(), which turns any exception into a status and a message; the
 * session state below is touched only by these functions (one thread); SUMO
 * is called only while g.phase == RUNNING, so SUMO's ProcessError for "no
 * simulation loaded" is never provoked; handles index g.vehicles, edge
 * indices index g.edges, and both are cleared at close. */
#ifdef BUSCA_SUMO_TRACI
#include <libsumo/libtraci.h>
namespace sumo = libtraci;
#define BACKEND_NAME "libtraci"
#else
#include <libsumo/libsumo.h>
namespace sumo = libsumo;
#define BACKEND_NAME "libsumo"
#endif

#include "busca_sumo.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <thread>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

extern char **environ;

namespace {

enum class Phase { idle, running, closed };

/* Variables subscribed in BUSCA_SUMO_READ_SUBSCRIPTIONS mode, as mask bits. */
enum : unsigned { V_EDGE = 1, V_LANE = 2, V_POS = 4, V_SPEED = 8, V_DIST = 16 };

struct Session {
  Phase phase = Phase::idle;
  std::vector<std::string> vehicles; /* handle -> id */
  std::unordered_map<std::string, int> vehicle_of;
  std::vector<int> by_id; /* handles in the order of their ids (read_order) */
  std::vector<std::vector<std::string>> lane_ids; /* edge index -> its lane ids */
  std::vector<int> seen;                           /* read_lanes: handle -> lane */
  /* ids "<letters><number>" ("car12", "bus7") -> handle, per prefix (fast_handle) */
  std::vector<std::pair<std::string, std::vector<int>>> numbered;
  size_t numbered_for = 0; /* g.vehicles.size() when numbered was built */
  std::vector<int> edge_hint;       /* handle -> last edge */
  std::vector<unsigned> subscribed; /* handle -> variable mask */
  std::vector<std::string> edges;   /* edge index -> id */
  std::unordered_map<std::string, int> edge_of;
  busca_sumo_read_mode read_mode = BUSCA_SUMO_READ_GETTERS;
  /* any-scenario queries (busca_netsim): caches, cleared at close */
  std::vector<std::string> info_type, info_vclass, info_line; /* handle -> */
  std::vector<char> info_known;                               /* handle -> filled */
  std::vector<std::string> stop_ids, stop_lanes;              /* bus stops */
  bool stops_read = false;
  std::vector<std::string> type_ids, type_vclass;             /* vehicle types */
  std::vector<double> type_speed;
  std::vector<int> ev_departed, ev_arrived, ev_tp_start, ev_tp_end;
  std::unordered_map<int, std::pair<std::string, double>> stop_end; /* extended stops */
  pid_t child = -1; /* libtraci: the sumo process we started */
  bool wait_child = false; /* libtraci: a sumo-gui that stays open: wait for it */
};

Session g;
char g_last_error[1024] = "";
std::vector<std::string> g_extra; /* busca_sumo_set_extra_options, kept across sessions */

const double NaN = std::numeric_limits<double>::quiet_NaN();

busca_sumo_read_mode default_read_mode() {
#ifdef BUSCA_SUMO_TRACI
  return BUSCA_SUMO_READ_SUBSCRIPTIONS;
#else
  return BUSCA_SUMO_READ_GETTERS;
#endif
}

/* Records a failure: last-error string and the caller's diag. */
busca_status fail(busca_diag *diag, busca_status st, const char *what, const char *msg) noexcept {
  std::snprintf(g_last_error, sizeof g_last_error, "%s: %s", what, msg);
  return busca_diag_set(diag, st, "%s", g_last_error);
}

/* Runs body, turning every exception into a status. */
template <class F> busca_status guarded(busca_diag *diag, const char *what, F &&body) noexcept {
  try {
    return body();
  } catch (const libsumo::TraCIException &e) {
    return fail(diag, BUSCA_ERR_SUMO, what, e.what());
  } catch (const libsumo::FatalTraCIError &e) {
    return fail(diag, BUSCA_ERR_SUMO, what, e.what());
  } catch (const std::bad_alloc &) {
    return fail(diag, BUSCA_ERR_NOMEM, what, "out of memory");
  } catch (const std::exception &e) {
    return fail(diag, BUSCA_ERR_SUMO, what, e.what());
  } catch (...) {
    return fail(diag, BUSCA_ERR_SUMO, what, "unknown C++ exception");
  }
}

/* Thrown inside guarded() bodies for busca's own argument/state errors. */
struct Error {
  busca_status status;
  std::string message;
};

/* libtraci writes to a socket: a SUMO that died must not kill us with
 * SIGPIPE. The signal is blocked in this thread during each call, and one
 * raised meanwhile is consumed; a no-op for libsumo. */
class SigpipeGuard {
public:
  SigpipeGuard() noexcept {
#ifdef BUSCA_SUMO_TRACI
    sigset_t pending;
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    sigemptyset(&pending);
    was_pending_ = sigpending(&pending) == 0 && sigismember(&pending, SIGPIPE) == 1;
    active_ = pthread_sigmask(SIG_BLOCK, &pipe_, &old_) == 0;
#endif
  }
  ~SigpipeGuard() {
#ifdef BUSCA_SUMO_TRACI
    if (!active_) return;
    sigset_t pending;
    sigemptyset(&pending);
    if (!was_pending_ && sigpending(&pending) == 0 && sigismember(&pending, SIGPIPE) == 1) {
      struct timespec zero = {0, 0};
      sigtimedwait(&pipe_, nullptr, &zero);
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
#endif
  }
  SigpipeGuard(const SigpipeGuard &) = delete;
  SigpipeGuard &operator=(const SigpipeGuard &) = delete;

private:
#ifdef BUSCA_SUMO_TRACI
  sigset_t pipe_, old_;
  bool was_pending_ = false, active_ = false;
#endif
};

template <class F> busca_status run(busca_diag *diag, const char *what, F &&body) noexcept {
  SigpipeGuard sigpipe;
  return guarded(diag, what, [&]() -> busca_status {
    try {
      body();
      return BUSCA_OK;
    } catch (const Error &e) {
      return fail(diag, e.status, what, e.message.c_str());
    }
  });
}

void require_running() {
  if (g.phase != Phase::running)
    throw Error{BUSCA_ERR_STATE, g.phase == Phase::idle
                                     ? "no SUMO session is running (call busca_sumo_start first)"
                                     : "the SUMO session was closed (start a new one first)"};
}

template <class T> void require_out(T *p, const char *name) {
  if (p == nullptr) throw Error{BUSCA_ERR_INVALID, std::string(name) + " is NULL"};
}

std::string require_str(const char *s, const char *name) {
  if (s == nullptr || s[0] == '\0')
    throw Error{BUSCA_ERR_INVALID, std::string(name) + " is NULL or empty"};
  return std::string(s);
}

const std::string &vehicle(int handle) {
  require_running();
  if (handle < 0 || handle >= static_cast<int>(g.vehicles.size()))
    throw Error{BUSCA_ERR_RANGE, "vehicle handle " + std::to_string(handle) + " not in 0.." +
                                     std::to_string(static_cast<long>(g.vehicles.size()) - 1)};
  return g.vehicles[static_cast<size_t>(handle)];
}

/* Checks every handle first (as vehicle() does, without its call per
 * handle: the bulk reads check the whole fleet every step). */
void check_handles(int n, const int *handles) {
  int size = static_cast<int>(g.vehicles.size());
  for (int k = 0; k < n; k++)
    if (handles[k] < 0 || handles[k] >= size) vehicle(handles[k]); /* throws */
}


const std::string &edge(int index) {
  if (index < 0 || index >= static_cast<int>(g.edges.size()))
    throw Error{BUSCA_ERR_RANGE, "edge index " + std::to_string(index) + " not in 0.." +
                                     std::to_string(static_cast<long>(g.edges.size()) - 1) +
                                     " (register edges with busca_sumo_edges_register)"};
  return g.edges[static_cast<size_t>(index)];
}

std::vector<std::string> id_list(int n, const char *const *ids, const char *name) {
  if (n < 0 || (n > 0 && ids == nullptr))
    throw Error{BUSCA_ERR_INVALID,
                std::string(name) + ": bad list (n = " + std::to_string(n) + ")"};
  std::vector<std::string> out;
  out.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; i++) out.push_back(require_str(ids[i], name));
  return out;
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/* Index of road id for handle h: the previous edge or its successor first. */
int edge_index(size_t h, const std::string &road) {
  int hint = g.edge_hint[h];
  int n = static_cast<int>(g.edges.size());
  if (hint >= 0 && hint < n) {
    if (g.edges[static_cast<size_t>(hint)] == road) return hint;
    int next = hint + 1 == n ? 0 : hint + 1;
    if (g.edges[static_cast<size_t>(next)] == road) {
      g.edge_hint[h] = next;
      return next;
    }
  }
  auto it = g.edge_of.find(road);
  int e = it == g.edge_of.end() ? -1 : it->second;
  g.edge_hint[h] = e;
  return e;
}

void forget_session() {
  g.info_type.clear();
  g.info_vclass.clear();
  g.info_line.clear();
  g.info_known.clear();
  g.stop_ids.clear();
  g.stop_lanes.clear();
  g.stops_read = false;
  g.type_ids.clear();
  g.type_vclass.clear();
  g.type_speed.clear();
  g.ev_departed.clear();
  g.ev_arrived.clear();
  g.ev_tp_start.clear();
  g.ev_tp_end.clear();
  g.stop_end.clear();
  g.vehicles.clear();
  g.vehicle_of.clear();
  g.by_id.clear();
  g.lane_ids.clear();
  g.seen.clear();
  g.numbered.clear();
  g.numbered_for = 0;
  g.edge_hint.clear();
  g.subscribed.clear();
  g.edges.clear();
  g.edge_of.clear();
}

int register_vehicle(const std::string &id) {
  auto it = g.vehicle_of.find(id);
  if (it != g.vehicle_of.end()) return it->second;
  int h = static_cast<int>(g.vehicles.size());
  g.vehicles.push_back(id);
  g.edge_hint.push_back(-1);
  g.subscribed.push_back(0);
  g.vehicle_of.emplace(id, h);
  return h;
}

/* SUMO's "Error: ..." lines (and their indented continuations), joined. */
std::string error_lines(const std::string &text) {
  std::string out;
  bool in_error = false;
  size_t start = 0;
  while (start < text.size()) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    std::string line = text.substr(start, nl - start);
    start = nl + 1;
    if (line.compare(0, 6, "Error:") == 0) {
      in_error = true;
      line = line.substr(line.size() > 7 ? 7 : 6);
    } else if (!(in_error && !line.empty() && line[0] == ' ')) {
      in_error = false;
      continue;
    }
    size_t b = line.find_first_not_of(' ');
    if (b == std::string::npos) continue;
    if (!out.empty()) out += ' ';
    out += line.substr(b);
  }
  return out;
}

/* ---- starting and ending a session ---------------------------------------- */
#ifndef BUSCA_SUMO_TRACI

/* libsumo: fd 2 is captured during start to get SUMO's error lines. */

class StderrCapture {
public:
  void begin() {
    std::fflush(stderr);
    std::cerr.flush();
    tmp_ = std::tmpfile();
    if (tmp_ == nullptr) return;
    saved_ = dup(STDERR_FILENO);
    if (saved_ < 0 || dup2(fileno(tmp_), STDERR_FILENO) < 0) {
      if (saved_ >= 0) close(saved_);
      saved_ = -1;
      std::fclose(tmp_);
      tmp_ = nullptr;
    }
  }
  /* Restores fd 2 and returns what was written meanwhile. */
  std::string end() noexcept {
    std::string text;
    if (tmp_ == nullptr) return text;
    std::fflush(stderr);
    std::cerr.flush();
    dup2(saved_, STDERR_FILENO);
    close(saved_);
    saved_ = -1;
    try {
      char buf[4096];
      size_t n;
      std::rewind(tmp_);
      while ((n = std::fread(buf, 1, sizeof buf, tmp_)) > 0 && text.size() < 65536)
        text.append(buf, n);
    } catch (...) {
    }
    std::fclose(tmp_);
    tmp_ = nullptr;
    return text;
  }
  ~StderrCapture() { end(); }

private:
  FILE *tmp_ = nullptr;
  int saved_ = -1;
};

void write_stderr(const std::string &text) noexcept {
  size_t done = 0;
  while (done < text.size()) {
    ssize_t n = write(STDERR_FILENO, text.data() + done, text.size() - done);
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
}

void start_session(const std::vector<std::string> &cmd) {
  StderrCapture cap;
  cap.begin();
  try {
    sumo::Simulation::start(cmd);
  } catch (const std::exception &e) {
    std::string details = error_lines(cap.end());
    std::string msg = e.what();
    if (!details.empty()) msg += ": " + details;
    throw Error{BUSCA_ERR_SUMO, msg};
  }
  write_stderr(cap.end());
}

void end_session() { sumo::Simulation::close(); }

#else /* libtraci: our own sumo child, so that its early exit is noticed */

/* Seconds to wait for a starting SUMO to accept the connection. */
const double CONNECT_TIMEOUT = 120.0;

/* A free TCP port on the loopback interface. */
int free_port() {
  int fd = socket(AF_INET, SOCK_STREAM, 0), port = -1;
  struct sockaddr_in a;
  socklen_t len = sizeof a;
  if (fd < 0) throw Error{BUSCA_ERR_IO, std::string("socket: ") + std::strerror(errno)};
  std::memset(&a, 0, sizeof a);
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  if (bind(fd, reinterpret_cast<struct sockaddr *>(&a), sizeof a) == 0 &&
      getsockname(fd, reinterpret_cast<struct sockaddr *>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  close(fd);
  if (port <= 0) throw Error{BUSCA_ERR_IO, "no free TCP port for TraCI"};
  return port;
}

/* A new temporary file for SUMO's --error-log ("" if none can be made). */
std::string temp_log() {
  const char *dir = std::getenv("TMPDIR");
  std::string path = std::string(dir && dir[0] ? dir : "/tmp") + "/busca_sumo_XXXXXX";
  std::vector<char> buf(path.begin(), path.end());
  buf.push_back('\0');
  int fd = mkstemp(buf.data());
  if (fd < 0) return "";
  close(fd);
  return std::string(buf.data());
}

std::string read_file(const std::string &path) {
  std::string text;
  FILE *f = path.empty() ? nullptr : std::fopen(path.c_str(), "r");
  if (f == nullptr) return text;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0 && text.size() < 65536) text.append(buf, n);
  std::fclose(f);
  return text;
}

pid_t spawn(const std::vector<std::string> &cmd) {
  std::vector<char *> argv;
  for (const std::string &a : cmd) argv.push_back(const_cast<char *>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid;
  int rc = posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (rc != 0) throw Error{BUSCA_ERR_SUMO, "cannot run '" + cmd[0] + "': " + std::strerror(rc)};
  return pid;
}

/* Connects to the child on port, failing as soon as it exits. */
void connect_child(pid_t pid, int port, const std::string &log) {
  auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      g.child = -1;
      std::string details = error_lines(read_file(log));
      std::string msg = "SUMO exited (status " +
                        std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                        ") before accepting the TraCI connection";
      msg += details.empty() ? " (its messages are on stderr)" : ": " + details;
      throw Error{BUSCA_ERR_SUMO, msg};
    }
    try {
      sumo::Simulation::init(port, 0, "localhost", "default", nullptr);
      return;
    } catch (const std::exception &) {
      std::chrono::duration<double> waited = std::chrono::steady_clock::now() - t0;
      if (waited.count() > CONNECT_TIMEOUT) throw;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

/* Waits up to 5 s for the child to exit, then terminates it. */
void reap_child() noexcept {
  if (g.child <= 0) return;
  pid_t pid = g.child;
  g.child = -1;
  if (g.wait_child) { /* the user closes the window */
    g.wait_child = false;
    while (waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
    }
    return;
  }
  for (int i = 0; i < 100; i++) {
    if (waitpid(pid, nullptr, WNOHANG) != 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
}

void start_session(const std::vector<std::string> &cmd_in) {
  std::vector<std::string> cmd = cmd_in;
  int port = free_port();
  bool own_log = true;
  for (const std::string &a : cmd) own_log = own_log && a != "--error-log";
  std::string log = own_log ? temp_log() : "";
  cmd.push_back("--remote-port");
  cmd.push_back(std::to_string(port));
  if (!log.empty()) {
    cmd.push_back("--error-log");
    cmd.push_back(log);
  }
  try {
    g.child = spawn(cmd);
    connect_child(g.child, port, log);
  } catch (...) {
    if (!log.empty()) unlink(log.c_str());
    if (g.child > 0) kill(g.child, SIGTERM);
    reap_child();
    throw;
  }
  if (!log.empty()) unlink(log.c_str()); /* SUMO keeps writing to the open file */
}

void end_session() {
  try {
    sumo::Simulation::close();
  } catch (...) {
    reap_child();
    throw;
  }
  reap_child();
}
#endif

/* ---- bulk read ---------------------------------------------------------- */

void mark_missing(const busca_sumo_state *out, size_t h) {
  if (out->edge) out->edge[h] = -1;
  if (out->lane) out->lane[h] = -1;
  if (out->pos) out->pos[h] = NaN;
  if (out->speed) out->speed[h] = NaN;
  if (out->distance) out->distance[h] = NaN;
}

/* A vehicle that is known but not on a registered edge (teleporting). */
bool off_road(const busca_sumo_state *out, size_t h, int e) {
  if (e >= 0) return false;
  if (out->lane) out->lane[h] = -1;
  if (out->pos) out->pos[h] = NaN;
  return true;
}

int read_getters(const busca_sumo_state *out) {
  int missing = 0;
  bool need_edge = out->edge != nullptr || out->lane != nullptr || out->pos != nullptr;
  for (size_t h = 0; h < g.vehicles.size(); h++) {
    const std::string &id = g.vehicles[h];
    try {
      int e = 0;
      if (need_edge) {
        e = edge_index(h, sumo::Vehicle::getRoadID(id));
        if (out->edge) out->edge[h] = e;
      }
      if (!off_road(out, h, e)) {
        if (out->lane) out->lane[h] = sumo::Vehicle::getLaneIndex(id);
        if (out->pos) out->pos[h] = sumo::Vehicle::getLanePosition(id);
      } else {
        missing++;
      }
      if (out->speed) out->speed[h] = sumo::Vehicle::getSpeed(id);
      if (out->distance) out->distance[h] = sumo::Vehicle::getDistance(id);
    } catch (const libsumo::TraCIException &) { /* not in the simulation */
      mark_missing(out, h);
      missing++;
    }
  }
  return missing;
}

unsigned wanted_mask(const busca_sumo_state *out) {
  unsigned m = 0;
  if (out->edge || out->lane || out->pos) m |= V_EDGE;
  if (out->lane) m |= V_LANE;
  if (out->pos) m |= V_POS;
  if (out->speed) m |= V_SPEED;
  if (out->distance) m |= V_DIST;
  return m;
}

std::vector<int> mask_vars(unsigned m) {
  std::vector<int> v;
  if (m & V_EDGE) v.push_back(libsumo::VAR_ROAD_ID);
  if (m & V_LANE) v.push_back(libsumo::VAR_LANE_INDEX);
  if (m & V_POS) v.push_back(libsumo::VAR_LANEPOSITION);
  if (m & V_SPEED) v.push_back(libsumo::VAR_SPEED);
  if (m & V_DIST) v.push_back(libsumo::VAR_DISTANCE);
  return v;
}

/* Subscribes handles whose subscription lacks some wanted variable. */
void ensure_subscribed(unsigned mask) {
  std::vector<int> vars;
  for (size_t h = 0; h < g.vehicles.size(); h++) {
    if ((g.subscribed[h] & mask) == mask) continue;
    unsigned m = g.subscribed[h] | mask;
    if (vars.empty() || mask_vars(m) != vars) vars = mask_vars(m);
    try {
      sumo::Vehicle::subscribe(g.vehicles[h], vars);
      g.subscribed[h] = m;
    } catch (const libsumo::TraCIException &) { /* not inserted yet */
    }
  }
}

double as_double(const libsumo::TraCIResults &r, int var) {
  auto it = r.find(var);
  if (it == r.end()) return NaN;
  auto d = dynamic_cast<const libsumo::TraCIDouble *>(it->second.get());
  return d ? d->value : NaN;
}

int as_int(const libsumo::TraCIResults &r, int var) {
  auto it = r.find(var);
  if (it == r.end()) return -1;
  auto d = dynamic_cast<const libsumo::TraCIInt *>(it->second.get());
  return d ? d->value : -1;
}

void read_one_result(const busca_sumo_state *out, size_t h, const libsumo::TraCIResults &r,
                     int *missing) {
  int e = 0;
  if (out->edge || out->lane || out->pos) {
    auto it = r.find(libsumo::VAR_ROAD_ID);
    auto s = it == r.end() ? nullptr : dynamic_cast<const libsumo::TraCIString *>(it->second.get());
    e = s ? edge_index(h, s->value) : -1;
    if (out->edge) out->edge[h] = e;
  }
  if (!off_road(out, h, e)) {
    if (out->lane) out->lane[h] = as_int(r, libsumo::VAR_LANE_INDEX);
    if (out->pos) out->pos[h] = as_double(r, libsumo::VAR_LANEPOSITION);
  } else {
    (*missing)++;
  }
  if (out->speed) out->speed[h] = as_double(r, libsumo::VAR_SPEED);
  if (out->distance) out->distance[h] = as_double(r, libsumo::VAR_DISTANCE);
}

int read_subscriptions(const busca_sumo_state *out) {
  int missing = 0;
  ensure_subscribed(wanted_mask(out));
  const libsumo::SubscriptionResults all = sumo::Vehicle::getAllSubscriptionResults();
  for (size_t h = 0; h < g.vehicles.size(); h++) {
    auto it = all.find(g.vehicles[h]);
    if (it == all.end() || it->second.empty()) {
      mark_missing(out, h);
      missing++;
      continue;
    }
    read_one_result(out, h, it->second, &missing);
  }
  return missing;
}

/* The order in which to read the listed vehicles: for the whole fleet in
 * handle order (the controllers' case) the order of their ids. SUMO finds
 * a vehicle by id in a std::map; asking in key order walks the tree along
 * nearly the same path from one call to the next, so its nodes stay in the
 * cache, where ids in handle order ("bus9", "bus10", ...) jump about the
 * tree. Only the order of the calls changes, never a value read. */
const int *read_order(int n, const int *handles) {
  if (n < 2 || static_cast<size_t>(n) != g.vehicles.size()) return handles;
  for (int k = 0; k < n; k++)
    if (handles[k] != k) return handles;
  if (g.by_id.size() != g.vehicles.size()) {
    g.by_id.resize(g.vehicles.size());
    for (size_t h = 0; h < g.by_id.size(); h++) g.by_id[h] = static_cast<int>(h);
    std::sort(g.by_id.begin(), g.by_id.end(), [](int a, int b) {
      return g.vehicles[static_cast<size_t>(a)] < g.vehicles[static_cast<size_t>(b)];
    });
  }
  return g.by_id.data();
}

/* busca_sumo_read_subset with one getter per value. */
int subset_getters(int n, const int *handles, double *distance, int *lane) {
  int m = 0;
  handles = read_order(n, handles);
  for (int k = 0; k < n; k++) {
    size_t h = static_cast<size_t>(handles[k]);
    const std::string &id = g.vehicles[h];
    try {
      if (distance) distance[h] = sumo::Vehicle::getDistance(id);
      if (lane) lane[h] = sumo::Vehicle::getLaneIndex(id);
    } catch (const libsumo::TraCIException &) { /* not in the simulation */
      if (distance) distance[h] = NaN;
      if (lane) lane[h] = -1;
      m++;
    }
  }
  return m;
}

/* An id "<prefix><number>" split: the prefix length, and the number (no
 * leading zeros, at most 7 digits); false for other ids. */
bool split_numbered(const std::string &id, size_t *prefix, long *number) {
  size_t n = id.size(), p = n;
  while (p > 0 && id[p - 1] >= '0' && id[p - 1] <= '9') --p;
  if (p == 0 || p == n || n - p > 7 || (id[p] == '0' && n - p > 1)) return false;
  long v = 0;
  for (size_t k = p; k < n; k++) v = 10 * v + (id[k] - '0');
  *prefix = p;
  *number = v;
  return true;
}

int handle_of(const std::string &id);

/* Handle of a registered id, -1 if none: busca's numbered ids through a
 * table (no hashing: read_lanes looks up every vehicle each step), others
 * through vehicle_of. */
int fast_handle(const std::string &id) {
  if (g.numbered_for != g.vehicles.size()) {
    g.numbered.clear();
    for (size_t h = 0; h < g.vehicles.size(); h++) {
      size_t p;
      long v;
      if (!split_numbered(g.vehicles[h], &p, &v)) continue;
      std::string prefix = g.vehicles[h].substr(0, p);
      size_t k = 0;
      while (k < g.numbered.size() && g.numbered[k].first != prefix) k++;
      if (k == g.numbered.size()) {
        if (k == 8) continue; /* few prefixes only; the rest go through the hash */
        g.numbered.emplace_back(prefix, std::vector<int>());
      }
      std::vector<int> &t = g.numbered[k].second;
      if (static_cast<size_t>(v) >= t.size()) t.resize(static_cast<size_t>(v) + 1, -1);
      t[static_cast<size_t>(v)] = static_cast<int>(h);
    }
    g.numbered_for = g.vehicles.size();
  }
  size_t p;
  long v;
  /* a table whose prefix has the id's length and first letter; the id
   * compared in full at the end (no prefix compare first) */
  if (split_numbered(id, &p, &v))
    for (const auto &t : g.numbered) {
      if (t.first.size() != p || t.first[0] != id[0] || static_cast<size_t>(v) >= t.second.size())
        continue;
      int h = t.second[static_cast<size_t>(v)];
      if (h >= 0 && g.vehicles[static_cast<size_t>(h)] == id) return h;
    }
  return handle_of(id);
}

/* busca_sumo_read_lanes in getter mode: every registered lane's vehicles. */
int lanes_from_lists(int n, const int *handles, int *lane) {
  if (g.lane_ids.size() != g.edges.size()) {
    g.lane_ids.assign(g.edges.size(), {});
    for (size_t e = 0; e < g.edges.size(); e++) {
      int k = sumo::Edge::getLaneNumber(g.edges[e]);
      for (int l = 0; l < k; l++) g.lane_ids[e].push_back(g.edges[e] + "_" + std::to_string(l));
    }
  }
  g.seen.assign(g.vehicles.size(), -1);
  for (const std::vector<std::string> &lanes : g.lane_ids)
    for (size_t l = 0; l < lanes.size(); l++)
      for (const std::string &id : sumo::Lane::getLastStepVehicleIDs(lanes[l])) {
        int h = fast_handle(id);
        if (h >= 0) g.seen[static_cast<size_t>(h)] = static_cast<int>(l);
      }
  int m = 0;
  for (int k = 0; k < n; k++) {
    size_t h = static_cast<size_t>(handles[k]);
    lane[h] = g.seen[h];
    m += lane[h] < 0;
  }
  return m;
}

/* busca_sumo_read_lanes_fleet in getter mode: the vehicle lists of lanes
 * 1, 2, ... and the vehicle count of lane 0, the unlisted vehicles in lane
 * 0; the full lists (lanes_from_lists) when the counts do not add up to the
 * fleet or a listed vehicle is not registered. */
int lanes_of_fleet(int *lane) {
  if (g.lane_ids.size() != g.edges.size()) {
    g.lane_ids.assign(g.edges.size(), {});
    for (size_t e = 0; e < g.edges.size(); e++) {
      int k = sumo::Edge::getLaneNumber(g.edges[e]);
      for (int l = 0; l < k; l++) g.lane_ids[e].push_back(g.edges[e] + "_" + std::to_string(l));
    }
  }
  size_t n = g.vehicles.size(), counted = 0;
  bool unknown = false;
  std::fill(lane, lane + n, 0);
  for (const std::vector<std::string> &lanes : g.lane_ids)
    for (size_t l = 0; l < lanes.size(); l++) {
      if (l == 0) {
        counted += static_cast<size_t>(sumo::Lane::getLastStepVehicleNumber(lanes[0]));
        continue;
      }
      for (const std::string &id : sumo::Lane::getLastStepVehicleIDs(lanes[l])) {
        int h = fast_handle(id);
        if (h < 0) unknown = true;
        else lane[h] = static_cast<int>(l);
        counted++;
      }
    }
  if (counted == n && !unknown) return 0;
  std::vector<int> all(n);
  for (size_t h = 0; h < n; h++) all[h] = static_cast<int>(h);
  return lanes_from_lists(static_cast<int>(n), all.data(), lane);
}

/* The same from subscription results (over libtraci they come with the step's
 * answer: no round trip per vehicle). A vehicle subscribed in this call is
 * read with getters once. */
int subset_subscriptions(int n, const int *handles, double *distance, int *lane) {
  unsigned mask = (distance ? V_DIST : 0u) | (lane ? V_LANE : 0u);
  if (mask == 0) return 0;
  int m = 0;
  std::vector<int> fresh;
  for (int k = 0; k < n; k++) {
    size_t h = static_cast<size_t>(handles[k]);
    if ((g.subscribed[h] & mask) == mask) continue;
    unsigned want = g.subscribed[h] | mask;
    try {
      sumo::Vehicle::subscribe(g.vehicles[h], mask_vars(want));
      g.subscribed[h] = want;
    } catch (const libsumo::TraCIException &) { /* not in the simulation */
    }
    fresh.push_back(handles[k]);
  }
  if (!fresh.empty()) m += subset_getters(static_cast<int>(fresh.size()), fresh.data(), distance, lane);
  if (fresh.size() == static_cast<size_t>(n)) return m;
  const libsumo::SubscriptionResults all = sumo::Vehicle::getAllSubscriptionResults();
  size_t f = 0;
  for (int k = 0; k < n; k++) {
    if (f < fresh.size() && fresh[f] == handles[k]) {
      f++;
      continue;
    }
    size_t h = static_cast<size_t>(handles[k]);
    auto it = all.find(g.vehicles[h]);
    if (it == all.end() || it->second.empty()) {
      if (distance) distance[h] = NaN;
      if (lane) lane[h] = -1;
      m++;
      continue;
    }
    if (distance) distance[h] = as_double(it->second, libsumo::VAR_DISTANCE);
    if (lane) lane[h] = as_int(it->second, libsumo::VAR_LANE_INDEX);
  }
  return m;
}

void unsubscribe_all() {
  for (size_t h = 0; h < g.vehicles.size(); h++) {
    if (g.subscribed[h] == 0) continue;
    try {
      sumo::Vehicle::unsubscribe(g.vehicles[h]);
    } catch (const libsumo::TraCIException &) {
    }
    g.subscribed[h] = 0;
  }
}

/* ---- vehicle types ------------------------------------------------------ */

void set_type_numbers(const std::string &id, const busca_sumo_vtype *t) {
  using VT = sumo::VehicleType;
  if (t->length >= 0) VT::setLength(id, t->length);
  if (t->min_gap >= 0) VT::setMinGap(id, t->min_gap);
  if (t->max_speed >= 0) VT::setMaxSpeed(id, t->max_speed);
  if (t->accel >= 0) VT::setAccel(id, t->accel);
  if (t->emergency_decel >= 0 && t->decel >= 0 && t->decel > t->emergency_decel) {
    VT::setDecel(id, t->decel); /* SUMO warns; the caller asked for it */
    VT::setEmergencyDecel(id, t->emergency_decel);
  } else {
    if (t->emergency_decel >= 0) VT::setEmergencyDecel(id, t->emergency_decel);
    if (t->decel >= 0) VT::setDecel(id, t->decel);
  }
  if (t->tau >= 0) VT::setTau(id, t->tau);
  if (t->sigma >= 0) VT::setImperfection(id, t->sigma);
  if (t->speed_factor >= 0) VT::setSpeedFactor(id, t->speed_factor);
  if (t->speed_dev >= 0) VT::setSpeedDeviation(id, t->speed_dev);
}

void add_type(const busca_sumo_vtype *t) {
  require_running();
  require_out(t, "vehicle type");
  std::string id = require_str(t->id, "vehicle type id");
  if (t->car_follow_model != nullptr && t->car_follow_model[0] != '\0')
    throw Error{BUSCA_ERR_UNSUPPORTED, "vehicle type '" + id +
                                           "': SUMO 1.15 cannot set carFollowModel '" +
                                           t->car_follow_model +
                                           "' at run time; define a type with that model in an "
                                           "additional file (-a) and use it as base"};
  std::string base = t->base ? t->base : "DEFAULT_VEHTYPE";
  sumo::VehicleType::copy(base, id);
  set_type_numbers(id, t);
  if (t->vclass != nullptr && t->vclass[0] != '\0')
    sumo::VehicleType::setVehicleClass(id, t->vclass);
  if (t->color_rgb >= 0)
    sumo::VehicleType::setColor(id,
                                libsumo::TraCIColor((t->color_rgb >> 16) & 255,
                                                    (t->color_rgb >> 8) & 255, t->color_rgb & 255));
}

void add_vehicle(const busca_sumo_vehicle *v, int *handle) {
  require_running();
  require_out(v, "vehicle");
  std::string id = require_str(v->id, "vehicle id");
  std::string route = require_str(v->route, "vehicle route");
  std::string type = v->type ? v->type : "DEFAULT_VEHTYPE";
  std::string depart = v->depart < 0 ? "now" : number(v->depart);
  std::string lane = v->depart_lane < 0 ? "first" : std::to_string(v->depart_lane);
  std::string pos = v->depart_pos < 0 ? "base" : number(v->depart_pos);
  std::string speed = v->depart_speed < 0 ? "0" : number(v->depart_speed);
  sumo::Vehicle::add(id, route, type, depart, lane, pos, speed);
  int h = register_vehicle(id);
  if (handle) *handle = h;
}

void cancel_stop(const std::string &id) {
  int state = sumo::Vehicle::getStopState(id);
  if (state & BUSCA_SUMO_STOPSTATE_STOPPED) {
    sumo::Vehicle::resume(id);
    return;
  }
  if (!sumo::Vehicle::getStops(id, 1).empty()) sumo::Vehicle::replaceStop(id, 0, "");
}


/* ---- any scenario ------------------------------------------------------- */

/* Whether a lane admits vehicles of class vclass (SUMO's allow/disallow). */
bool lane_allows(const std::string &lane_id, const std::string &vclass) {
  std::vector<std::string> allowed = sumo::Lane::getAllowed(lane_id);
  std::vector<std::string> denied = sumo::Lane::getDisallowed(lane_id);
  bool ok = allowed.empty();
  for (const std::string &c : allowed) ok = ok || c == vclass;
  for (const std::string &c : denied) ok = ok && c != vclass;
  return ok;
}

/* "edge_k" -> registered edge index and k; false if not of that form. */
bool split_lane(const std::string &lane_id, int *edge_out, int *lane_out) {
  size_t u = lane_id.rfind('_');
  if (u == std::string::npos || u + 1 >= lane_id.size()) return false;
  auto it = g.edge_of.find(lane_id.substr(0, u));
  if (it == g.edge_of.end()) return false;
  char *end = nullptr;
  long k = std::strtol(lane_id.c_str() + u + 1, &end, 10);
  if (end == nullptr || *end != '\0' || k < 0) return false;
  *edge_out = it->second;
  *lane_out = static_cast<int>(k);
  return true;
}

std::string lane_name(int edge_index_, int lane) {
  if (lane < 0) throw Error{BUSCA_ERR_RANGE, "lane index " + std::to_string(lane) + " < 0"};
  return edge(edge_index_) + "_" + std::to_string(lane);
}

int handle_of(const std::string &id) {
  auto it = g.vehicle_of.find(id);
  return it == g.vehicle_of.end() ? -1 : it->second;
}

double valid_or_nan(double v) { return v <= libsumo::INVALID_DOUBLE_VALUE / 2 ? NaN : v; }

void read_bus_stops() {
  if (g.stops_read) return;
  std::vector<std::string> ids = sumo::BusStop::getIDList();
  std::vector<std::string> lanes;
  for (const std::string &id : ids) lanes.push_back(sumo::BusStop::getLaneID(id));
  g.stop_ids = std::move(ids);
  g.stop_lanes = std::move(lanes);
  g.stops_read = true;
}

void fill_info(int h) {
  size_t k = static_cast<size_t>(h);
  if (g.info_known.size() <= k) {
    g.info_known.resize(g.vehicles.size(), 0);
    g.info_type.resize(g.vehicles.size());
    g.info_vclass.resize(g.vehicles.size());
    g.info_line.resize(g.vehicles.size());
  }
  if (g.info_known[k]) return;
  const std::string &id = g.vehicles[k];
  g.info_type[k] = sumo::Vehicle::getTypeID(id);
  g.info_vclass[k] = sumo::VehicleType::getVehicleClass(g.info_type[k]);
  g.info_line[k] = sumo::Vehicle::getLine(id);
  g.info_known[k] = 1;
}

void to_handles(const std::vector<std::string> &ids, std::vector<int> &out, bool add) {
  out.clear();
  for (const std::string &id : ids) {
    int h = add ? register_vehicle(id) : handle_of(id);
    if (h >= 0) out.push_back(h);
  }
}

/* Index of the vehicle's stop at bus_stop (or at edge/pos), -1 if none. */
int find_stop(const std::vector<libsumo::TraCINextStopData> &stops, const char *bus_stop,
              int edge_index_, double pos) {
  for (size_t k = 0; k < stops.size(); k++) {
    const libsumo::TraCINextStopData &d = stops[k];
    if (bus_stop != nullptr) {
      if (d.stoppingPlaceID == bus_stop) return static_cast<int>(k);
      continue;
    }
    int e = -1, l = -1;
    if (d.stoppingPlaceID.empty() && split_lane(d.lane, &e, &l) && e == edge_index_ &&
        std::fabs(d.endPos - pos) < 0.1)
      return static_cast<int>(k);
  }
  return -1;
}
/* One int getter per listed vehicle into out[handle]; -1 for a vehicle
 * not in the simulation (every handle checked first). */
template <class G> void read_each(int n, const int *handles, int *out, const char *name, G get) {
  require_running();
  if (n < 0) throw Error{BUSCA_ERR_RANGE, "subset size " + std::to_string(n) + " < 0"};
  if (n > 0) {
    require_out(handles, "handles");
    require_out(out, name);
  }
  for (int k = 0; k < n; k++) vehicle(handles[k]);
  for (int k = 0; k < n; k++) {
    size_t h = static_cast<size_t>(handles[k]);
    try {
      out[h] = get(g.vehicles[h]);
    } catch (const libsumo::TraCIException &) {
      out[h] = -1;
    }
  }
}

} // namespace

/* ======================================================================== */

extern "C" {

const char *busca_sumo_backend(void) noexcept { return BACKEND_NAME; }

busca_status busca_sumo_start(const char *program, int argc, const char *const *argv,
                              busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_start", [&] {
    if (g.phase == Phase::running)
      throw Error{BUSCA_ERR_STATE, "a SUMO session is already running in this process; "
                                   "libsumo supports one"};
    std::vector<std::string> cmd{program ? program : "sumo"};
#ifndef BUSCA_SUMO_TRACI
    /* libsumo's in-process GUI aborts the process when there is no display */
    if (cmd[0].find("gui") != std::string::npos)
      throw Error{BUSCA_ERR_UNSUPPORTED, "'" + cmd[0] +
                                             "' needs the libtraci bridge "
                                             "(busca_sumo_bridge_traci); libsumo runs plain sumo"};
#endif
    std::vector<std::string> opts = id_list(argc, argv, "SUMO option");
    cmd.insert(cmd.end(), opts.begin(), opts.end());
    cmd.insert(cmd.end(), g_extra.begin(), g_extra.end());
    forget_session();
#ifdef BUSCA_SUMO_TRACI
    bool quits = false;
    for (const std::string &a : cmd) quits = quits || a == "--quit-on-end";
    g.wait_child = cmd[0].find("gui") != std::string::npos && !quits;
#endif
    start_session(cmd);
    g.phase = Phase::running;
    g.read_mode = default_read_mode();
  });
}

busca_status busca_sumo_step(busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_step", [&] {
    require_running();
    sumo::Simulation::step();
  });
}

busca_status busca_sumo_close(busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_close", [&] {
    if (g.phase != Phase::running) return;
    g.phase = Phase::closed;
    forget_session();
    end_session();
  });
}

int busca_sumo_running(void) noexcept { return g.phase == Phase::running; }

busca_status busca_sumo_time(double *time, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_time", [&] {
    require_out(time, "time");
    require_running();
    *time = sumo::Simulation::getTime();
  });
}

const char *busca_sumo_last_error(void) noexcept { return g_last_error; }

busca_status busca_sumo_edges_register(int n, const char *const *edge_ids,
                                       busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_edges_register", [&] {
    require_running();
    std::vector<std::string> ids = id_list(n, edge_ids, "edge id");
    std::unordered_map<std::string, int> index;
    for (size_t i = 0; i < ids.size(); i++) {
      sumo::Edge::getLaneNumber(ids[i]); /* throws for an unknown edge */
      if (!index.emplace(ids[i], static_cast<int>(i)).second)
        throw Error{BUSCA_ERR_INVALID, "edge '" + ids[i] + "' listed twice"};
    }
    g.edges = std::move(ids);
    g.edge_of = std::move(index);
    for (int &hint : g.edge_hint) hint = -1;
  });
}

int busca_sumo_edge_count(void) noexcept { return static_cast<int>(g.edges.size()); }

busca_status busca_sumo_edge_lane_count(const char *edge_id, int *lanes,
                                        busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_edge_lane_count", [&] {
    require_out(lanes, "lanes");
    require_running();
    *lanes = sumo::Edge::getLaneNumber(require_str(edge_id, "edge id"));
  });
}

busca_status busca_sumo_lane_info(const char *lane_id, double *length, int *bus_allowed,
                                  busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_lane_info", [&] {
    require_running();
    std::string id = require_str(lane_id, "lane id");
    double len = sumo::Lane::getLength(id);
    if (length) *length = len;
    if (bus_allowed) *bus_allowed = lane_allows(id, "bus") ? 1 : 0;
  });
}

busca_status busca_sumo_lane_allows(const char *lane_id, const char *vclass, int *allowed,
                                    busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_lane_allows", [&] {
    require_out(allowed, "allowed");
    require_running();
    *allowed = lane_allows(require_str(lane_id, "lane id"), require_str(vclass, "vClass")) ? 1 : 0;
  });
}

busca_status busca_sumo_lane_stats(const char *lane_id, int *vehicles, double *mean_speed,
                                   busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_lane_stats", [&] {
    require_running();
    std::string id = require_str(lane_id, "lane id");
    if (vehicles) *vehicles = sumo::Lane::getLastStepVehicleNumber(id);
    if (mean_speed) *mean_speed = sumo::Lane::getLastStepMeanSpeed(id);
  });
}

busca_status busca_sumo_route_add(const char *route_id, int n, const char *const *edge_ids,
                                  busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_route_add", [&] {
    require_running();
    std::string id = require_str(route_id, "route id");
    std::vector<std::string> ids = id_list(n, edge_ids, "edge id");
    if (ids.empty()) throw Error{BUSCA_ERR_INVALID, "route '" + id + "' has no edges"};
    sumo::Route::add(id, ids);
  });
}

busca_sumo_vtype busca_sumo_vtype_default(void) noexcept {
  busca_sumo_vtype t;
  t.id = nullptr;
  t.base = nullptr;
  t.length = t.min_gap = t.max_speed = -1.0;
  t.accel = t.decel = t.emergency_decel = -1.0;
  t.tau = t.sigma = t.speed_factor = t.speed_dev = -1.0;
  t.vclass = nullptr;
  t.car_follow_model = nullptr;
  t.color_rgb = -1;
  return t;
}

busca_status busca_sumo_vtype_add(const busca_sumo_vtype *type, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vtype_add", [&] { add_type(type); });
}

busca_sumo_vehicle busca_sumo_vehicle_default(void) noexcept {
  busca_sumo_vehicle v;
  v.id = nullptr;
  v.route = nullptr;
  v.type = nullptr;
  v.depart_lane = -1;
  v.depart_pos = -1.0;
  v.depart_speed = -1.0;
  v.depart = -1.0;
  return v;
}

busca_status busca_sumo_vehicle_add(const busca_sumo_vehicle *vehicle, int *handle,
                                    busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_add", [&] { add_vehicle(vehicle, handle); });
}

busca_status busca_sumo_vehicle_register(const char *vehicle_id, int *handle,
                                         busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_register", [&] {
    require_running();
    int h = register_vehicle(require_str(vehicle_id, "vehicle id"));
    if (handle) *handle = h;
  });
}

int busca_sumo_vehicle_count(void) noexcept { return static_cast<int>(g.vehicles.size()); }

const char *busca_sumo_vehicle_id(int handle) noexcept {
  if (handle < 0 || handle >= static_cast<int>(g.vehicles.size())) return nullptr;
  return g.vehicles[static_cast<size_t>(handle)].c_str();
}

busca_status busca_sumo_pending_count(int *pending, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_pending_count", [&] {
    require_out(pending, "pending");
    require_running();
    *pending = static_cast<int>(sumo::Simulation::getPendingVehicles().size());
  });
}

busca_status busca_sumo_read(const busca_sumo_state *out, int *missing, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_read", [&] {
    require_out(out, "state");
    require_running();
    int m =
        g.read_mode == BUSCA_SUMO_READ_SUBSCRIPTIONS ? read_subscriptions(out) : read_getters(out);
    if (missing) *missing = m;
  });
}

busca_status busca_sumo_read_subset(int n, const int *handles, double *distance, int *lane,
                                    int *missing, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_read_subset", [&] {
    require_running();
    if (n < 0) throw Error{BUSCA_ERR_RANGE, "subset size " + std::to_string(n) + " < 0"};
    if (n > 0) require_out(handles, "handles");
    check_handles(n, handles);
    int m = g.read_mode == BUSCA_SUMO_READ_SUBSCRIPTIONS
                ? subset_subscriptions(n, handles, distance, lane)
                : subset_getters(n, handles, distance, lane);
    if (missing) *missing = m;
  });
}

busca_status busca_sumo_read_lanes(int n, const int *handles, int *lane, int *missing,
                                   busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_read_lanes", [&] {
    require_running();
    if (n < 0) throw Error{BUSCA_ERR_RANGE, "subset size " + std::to_string(n) + " < 0"};
    if (n > 0) {
      require_out(handles, "handles");
      require_out(lane, "lane");
    }
    check_handles(n, handles);
    int m = g.read_mode == BUSCA_SUMO_READ_SUBSCRIPTIONS
                ? subset_subscriptions(n, handles, nullptr, lane)
                : lanes_from_lists(n, handles, lane);
    if (missing) *missing = m;
  });
}

busca_status busca_sumo_read_lanes_fleet(int *lane, int *missing, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_read_lanes_fleet", [&] {
    require_running();
    int n = static_cast<int>(g.vehicles.size());
    if (n > 0) require_out(lane, "lane");
    int m = 0;
    if (g.read_mode == BUSCA_SUMO_READ_SUBSCRIPTIONS) {
      std::vector<int> all(static_cast<size_t>(n));
      for (int h = 0; h < n; h++) all[static_cast<size_t>(h)] = h;
      m = subset_subscriptions(n, all.data(), nullptr, lane);
    } else {
      m = lanes_of_fleet(lane);
    }
    if (missing) *missing = m;
  });
}

busca_status busca_sumo_set_read_mode(int mode, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_set_read_mode", [&] {
    require_running();
    if (mode != BUSCA_SUMO_READ_GETTERS && mode != BUSCA_SUMO_READ_SUBSCRIPTIONS)
      throw Error{BUSCA_ERR_INVALID, "unknown read mode " + std::to_string(mode)};
    if (mode == BUSCA_SUMO_READ_GETTERS) unsubscribe_all();
    g.read_mode = static_cast<busca_sumo_read_mode>(mode);
  });
}

busca_status busca_sumo_counters_read(busca_sumo_counters *out, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_counters_read", [&] {
    require_out(out, "counters");
    require_running();
    out->teleports_starting = sumo::Simulation::getStartingTeleportNumber();
    out->colliding = sumo::Simulation::getCollidingVehiclesNumber();
    out->in_network = sumo::Vehicle::getIDCount();
    out->arrived = sumo::Simulation::getArrivedNumber();
  });
}

busca_status busca_sumo_counters_read_events(busca_sumo_counters *out,
                                             busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_counters_read_events", [&] {
    require_out(out, "counters");
    require_running();
    out->teleports_starting = sumo::Simulation::getStartingTeleportNumber();
    out->colliding = sumo::Simulation::getCollidingVehiclesNumber();
    out->in_network = -1;
    out->arrived = sumo::Simulation::getArrivedNumber();
  });
}

busca_status busca_sumo_colliding_ids(char *buf, size_t size, int *count,
                                      busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_colliding_ids", [&] {
    require_out(buf, "buffer");
    if (size == 0) throw Error{BUSCA_ERR_RANGE, "buffer size 0"};
    buf[0] = '\0';
    require_running();
    std::vector<std::string> ids = sumo::Simulation::getCollidingVehiclesIDList();
    if (count) *count = static_cast<int>(ids.size());
    std::string text;
    for (size_t k = 0; k < ids.size(); k++) text += (k ? ", " : "") + ids[k];
    if (text.size() >= size && size > 4) text = text.substr(0, size - 4) + "...";
    std::snprintf(buf, size, "%s", text.c_str());
  });
}

busca_status busca_sumo_set_extra_options(int argc, const char *const *argv,
                                          busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_set_extra_options",
             [&] { g_extra = id_list(argc, argv, "SUMO option"); });
}

busca_status busca_sumo_vehicle_set_stop(int handle, int edge_index_, double pos, int lane,
                                         double duration, int flags, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_set_stop", [&] {
    const std::string &id = vehicle(handle);
    const std::string &e = edge(edge_index_);
    if (!(duration >= 0)) throw Error{BUSCA_ERR_RANGE, "stop duration must be >= 0 s"};
    sumo::Vehicle::setStop(id, e, pos, lane, duration, flags);
  });
}

busca_status busca_sumo_vehicle_set_bus_stop(int handle, const char *stop_id, double duration,
                                             busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_set_bus_stop", [&] {
    const std::string &id = vehicle(handle);
    std::string stop = require_str(stop_id, "bus stop id");
    if (!(duration >= 0)) throw Error{BUSCA_ERR_RANGE, "stop duration must be >= 0 s"};
    sumo::Vehicle::setStop(id, stop, 1.0, 0, duration, libsumo::STOP_BUS_STOP);
  });
}

busca_status busca_sumo_vehicle_cancel_stop(int handle, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_cancel_stop", [&] { cancel_stop(vehicle(handle)); });
}

busca_status busca_sumo_vehicle_resume(int handle, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_resume", [&] { sumo::Vehicle::resume(vehicle(handle)); });
}

busca_status busca_sumo_vehicle_stop_state(int handle, int *state, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_stop_state", [&] {
    require_out(state, "state");
    *state = sumo::Vehicle::getStopState(vehicle(handle));
  });
}

busca_status busca_sumo_vehicle_is_stopped(int handle, int *stopped, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_is_stopped", [&] {
    require_out(stopped, "stopped");
    int s = sumo::Vehicle::getStopState(vehicle(handle));
    *stopped = (s & BUSCA_SUMO_STOPSTATE_STOPPED) ? 1 : 0;
  });
}

busca_status busca_sumo_vehicle_set_speed(int handle, double speed, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_set_speed",
             [&] { sumo::Vehicle::setSpeed(vehicle(handle), speed); });
}

busca_status busca_sumo_vehicle_set_parameter(int handle, const char *key, const char *value,
                                              busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_set_parameter", [&] {
    const std::string &id = vehicle(handle);
    sumo::Vehicle::setParameter(id, require_str(key, "parameter key"),
                                require_str(value, "parameter value"));
  });
}

busca_status busca_sumo_vehicle_set_speed_mode(int handle, int mode, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_set_speed_mode",
             [&] { sumo::Vehicle::setSpeedMode(vehicle(handle), mode); });
}

busca_status busca_sumo_vehicle_set_lane_change_mode(int handle, int mode,
                                                     busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_set_lane_change_mode",
             [&] { sumo::Vehicle::setLaneChangeMode(vehicle(handle), mode); });
}

busca_status busca_sumo_vehicle_set_route_id(int handle, const char *route_id,
                                             busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_set_route_id", [&] {
    const std::string &id = vehicle(handle);
    sumo::Vehicle::setRouteID(id, require_str(route_id, "route id"));
  });
}

busca_status busca_sumo_vehicle_set_route(int handle, int n, const char *const *edge_ids,
                                          busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_set_route", [&] {
    const std::string &id = vehicle(handle);
    std::vector<std::string> ids = id_list(n, edge_ids, "edge id");
    if (ids.empty()) throw Error{BUSCA_ERR_INVALID, "route has no edges"};
    sumo::Vehicle::setRoute(id, ids);
  });
}

busca_status busca_sumo_vehicle_road(int handle, int *edge_out, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_road", [&] {
    require_out(edge_out, "edge");
    const std::string &id = vehicle(handle);
    *edge_out = edge_index(static_cast<size_t>(handle), sumo::Vehicle::getRoadID(id));
  });
}

busca_status busca_sumo_vehicle_route_index(int handle, int *index, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_route_index", [&] {
    require_out(index, "index");
    *index = sumo::Vehicle::getRouteIndex(vehicle(handle));
  });
}

busca_status busca_sumo_vehicle_xy(int handle, double *x, double *y, double *angle,
                                   busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_xy", [&] {
    const std::string &id = vehicle(handle);
    libsumo::TraCIPosition p = sumo::Vehicle::getPosition(id);
    if (x) *x = p.x;
    if (y) *y = p.y;
    if (angle) *angle = sumo::Vehicle::getAngle(id);
  });
}

busca_status busca_sumo_edges_register_all(busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_edges_register_all", [&] {
    require_running();
    std::vector<std::string> ids = sumo::Edge::getIDList();
    std::unordered_map<std::string, int> index;
    for (size_t i = 0; i < ids.size(); i++) index.emplace(ids[i], static_cast<int>(i));
    g.edges = std::move(ids);
    g.edge_of = std::move(index);
    for (int &hint : g.edge_hint) hint = -1;
  });
}

const char *busca_sumo_edge_id(int e) noexcept {
  if (e < 0 || e >= static_cast<int>(g.edges.size())) return nullptr;
  return g.edges[static_cast<size_t>(e)].c_str();
}

int busca_sumo_edge_find(const char *edge_id) noexcept {
  if (edge_id == nullptr) return -1;
  try {
    auto it = g.edge_of.find(edge_id);
    return it == g.edge_of.end() ? -1 : it->second;
  } catch (...) {
    return -1;
  }
}

busca_status busca_sumo_lane_links(int edge_index_, int lane, int cap, int *to_edge,
                                   int *to_lane, int *via_edge, int *via_lane, int *n,
                                   busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_lane_links", [&] {
    require_running();
    require_out(n, "n");
    std::vector<libsumo::TraCIConnection> links =
        sumo::Lane::getLinks(lane_name(edge_index_, lane));
    *n = static_cast<int>(links.size());
    for (int k = 0; k < cap && k < *n; k++) {
      const libsumo::TraCIConnection &c = links[static_cast<size_t>(k)];
      int e = -1, l = -1, ve = -1, vl = -1;
      split_lane(c.approachedLane, &e, &l);
      if (!c.approachedInternal.empty()) split_lane(c.approachedInternal, &ve, &vl);
      if (to_edge) to_edge[k] = e;
      if (to_lane) to_lane[k] = l;
      if (via_edge) via_edge[k] = ve;
      if (via_lane) via_lane[k] = vl;
    }
  });
}

busca_status busca_sumo_lane_vehicles(int edge_index_, int lane, int cap, int *handles,
                                      double *pos, int *n, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_lane_vehicles", [&] {
    require_running();
    require_out(n, "n");
    std::vector<std::string> ids = sumo::Lane::getLastStepVehicleIDs(lane_name(edge_index_, lane));
    *n = static_cast<int>(ids.size());
    for (int k = 0; k < cap && k < *n; k++) {
      const std::string &id = ids[static_cast<size_t>(k)];
      if (handles) handles[k] = handle_of(id);
      if (pos) pos[k] = sumo::Vehicle::getLanePosition(id);
    }
  });
}

busca_status busca_sumo_delta_t(double *dt, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_delta_t", [&] {
    require_out(dt, "dt");
    require_running();
    *dt = sumo::Simulation::getDeltaT();
  });
}

busca_status busca_sumo_bus_stop_count(int *n, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_bus_stop_count", [&] {
    require_out(n, "n");
    require_running();
    read_bus_stops();
    *n = static_cast<int>(g.stop_ids.size());
  });
}

busca_status busca_sumo_bus_stop_get(int k, const char **id, int *edge_out, int *lane,
                                     double *start_pos, double *end_pos,
                                     busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_bus_stop_get", [&] {
    require_running();
    read_bus_stops();
    if (k < 0 || k >= static_cast<int>(g.stop_ids.size()))
      throw Error{BUSCA_ERR_RANGE, "bus stop " + std::to_string(k) + " out of range"};
    const std::string &sid = g.stop_ids[static_cast<size_t>(k)];
    int e = -1, l = -1;
    if (!split_lane(g.stop_lanes[static_cast<size_t>(k)], &e, &l))
      throw Error{BUSCA_ERR_SUMO, "bus stop '" + sid + "': lane '" +
                                      g.stop_lanes[static_cast<size_t>(k)] +
                                      "' is not on a registered edge"};
    if (id) *id = sid.c_str();
    if (edge_out) *edge_out = e;
    if (lane) *lane = l;
    if (start_pos) *start_pos = sumo::BusStop::getStartPos(sid);
    if (end_pos) *end_pos = sumo::BusStop::getEndPos(sid);
  });
}

busca_status busca_sumo_vtype_count(int *n, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vtype_count", [&] {
    require_out(n, "n");
    require_running();
    std::vector<std::string> ids = sumo::VehicleType::getIDList();
    std::vector<std::string> vclass;
    std::vector<double> speed;
    for (const std::string &id : ids) {
      vclass.push_back(sumo::VehicleType::getVehicleClass(id));
      speed.push_back(sumo::VehicleType::getMaxSpeed(id));
    }
    g.type_ids = std::move(ids);
    g.type_vclass = std::move(vclass);
    g.type_speed = std::move(speed);
    *n = static_cast<int>(g.type_ids.size());
  });
}

busca_status busca_sumo_vtype_get(int k, const char **id, const char **vclass, double *max_speed,
                                  busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vtype_get", [&] {
    require_running();
    if (k < 0 || k >= static_cast<int>(g.type_ids.size()))
      throw Error{BUSCA_ERR_RANGE, "vehicle type " + std::to_string(k) +
                                       " out of range (call busca_sumo_vtype_count first)"};
    size_t i = static_cast<size_t>(k);
    if (id) *id = g.type_ids[i].c_str();
    if (vclass) *vclass = g.type_vclass[i].c_str();
    if (max_speed) *max_speed = g.type_speed[i];
  });
}

busca_status busca_sumo_vtype_set_sigma(const char *type_id, double sigma,
                                        busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vtype_set_sigma", [&] {
    require_running();
    if (!(sigma >= 0 && sigma <= 1)) throw Error{BUSCA_ERR_RANGE, "sigma must be in [0, 1]"};
    sumo::VehicleType::setImperfection(require_str(type_id, "vehicle type id"), sigma);
  });
}

busca_status busca_sumo_events_read(busca_sumo_events *out, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_events_read", [&] {
    require_out(out, "events");
    require_running();
    to_handles(sumo::Simulation::getDepartedIDList(), g.ev_departed, true);
    to_handles(sumo::Simulation::getArrivedIDList(), g.ev_arrived, false);
    to_handles(sumo::Simulation::getStartingTeleportIDList(), g.ev_tp_start, false);
    to_handles(sumo::Simulation::getEndingTeleportIDList(), g.ev_tp_end, false);
    out->departed_count = static_cast<int>(g.ev_departed.size());
    out->departed = g.ev_departed.data();
    out->arrived_count = static_cast<int>(g.ev_arrived.size());
    out->arrived = g.ev_arrived.data();
    out->teleport_start_count = static_cast<int>(g.ev_tp_start.size());
    out->teleport_start = g.ev_tp_start.data();
    out->teleport_end_count = static_cast<int>(g.ev_tp_end.size());
    out->teleport_end = g.ev_tp_end.data();
    out->colliding = sumo::Simulation::getCollidingVehiclesNumber();
  });
}

busca_status busca_sumo_vehicle_info(int handle, const char **type_id, const char **vclass,
                                     const char **line, double *max_speed,
                                     busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_info", [&] {
    const std::string &id = vehicle(handle);
    fill_info(handle);
    size_t k = static_cast<size_t>(handle);
    if (type_id) *type_id = g.info_type[k].c_str();
    if (vclass) *vclass = g.info_vclass[k].c_str();
    if (line) *line = g.info_line[k].c_str();
    if (max_speed) *max_speed = sumo::Vehicle::getMaxSpeed(id);
  });
}

busca_status busca_sumo_vehicle_route_edges(int handle, int cap, int *edges, int *n,
                                            busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_route_edges", [&] {
    require_out(n, "n");
    std::vector<std::string> route = sumo::Vehicle::getRoute(vehicle(handle));
    *n = static_cast<int>(route.size());
    for (int k = 0; k < cap && k < *n; k++) {
      auto it = g.edge_of.find(route[static_cast<size_t>(k)]);
      edges[k] = it == g.edge_of.end() ? -1 : it->second;
    }
  });
}

busca_status busca_sumo_read_route_index(int n, const int *handles, int *index,
                                         busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_read_route_index", [&] {
    read_each(n, handles, index, "index",
              [](const std::string &id) { return sumo::Vehicle::getRouteIndex(id); });
  });
}

busca_status busca_sumo_vehicle_where(int handle, int *edge_out, int *lane, double *pos,
                                      busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_where", [&] {
    const std::string &id = vehicle(handle);
    int e = edge_index(static_cast<size_t>(handle), sumo::Vehicle::getRoadID(id));
    if (edge_out) *edge_out = e;
    if (lane) *lane = e < 0 ? -1 : sumo::Vehicle::getLaneIndex(id);
    if (pos) *pos = e < 0 ? NaN : sumo::Vehicle::getLanePosition(id);
  });
}

busca_status busca_sumo_vehicle_driving_distance(int handle, int edge_index_, double pos,
                                                 int lane, double *distance,
                                                 busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_driving_distance", [&] {
    require_out(distance, "distance");
    const std::string &id = vehicle(handle);
    *distance = valid_or_nan(sumo::Vehicle::getDrivingDistance(id, edge(edge_index_), pos, lane));
  });
}

busca_status busca_sumo_vehicle_stops(int handle, int cap, busca_sumo_stop *stops, int *n,
                                      busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_stops", [&] {
    require_out(n, "n");
    std::vector<libsumo::TraCINextStopData> all = sumo::Vehicle::getStops(vehicle(handle), 0);
    *n = static_cast<int>(all.size());
    for (int k = 0; k < cap && k < *n; k++) {
      const libsumo::TraCINextStopData &d = all[static_cast<size_t>(k)];
      busca_sumo_stop &o = stops[k];
      std::snprintf(o.place, sizeof o.place, "%s", d.stoppingPlaceID.c_str());
      o.edge = o.lane = -1;
      split_lane(d.lane, &o.edge, &o.lane);
      o.end_pos = d.endPos;
      o.duration = valid_or_nan(d.duration);
      o.until = valid_or_nan(d.until);
      o.flags = d.stopFlags;
    }
  });
}

busca_status busca_sumo_vehicle_remove_bus_stops(int handle, int *removed,
                                                 busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_remove_bus_stops", [&] {
    const std::string &id = vehicle(handle);
    std::vector<libsumo::TraCINextStopData> all = sumo::Vehicle::getStops(id, 0);
    int count = 0;
    for (size_t k = all.size(); k-- > 0;) {
      if (!(all[k].stopFlags & libsumo::STOP_BUS_STOP)) continue;
      if (k == 0 && (sumo::Vehicle::getStopState(id) & BUSCA_SUMO_STOPSTATE_STOPPED))
        sumo::Vehicle::resume(id);
      else
        sumo::Vehicle::replaceStop(id, static_cast<int>(k), "");
      count++;
    }
    if (removed) *removed = count;
  });
}

busca_status busca_sumo_vehicle_cancel_stop_at(int handle, const char *bus_stop, int edge_index_,
                                               double pos, busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_cancel_stop_at", [&] {
    const std::string &id = vehicle(handle);
    std::vector<libsumo::TraCINextStopData> all = sumo::Vehicle::getStops(id, 0);
    int k = find_stop(all, bus_stop, edge_index_, pos);
    if (k < 0) return;
    if (k == 0 && (sumo::Vehicle::getStopState(id) & BUSCA_SUMO_STOPSTATE_STOPPED))
      sumo::Vehicle::resume(id);
    else
      sumo::Vehicle::replaceStop(id, k, "");
  });
}

busca_status busca_sumo_vehicle_extend_stop(int handle, const char *bus_stop, int edge_index_,
                                            double pos, double duration,
                                            busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_extend_stop", [&] {
    const std::string &id = vehicle(handle);
    std::vector<libsumo::TraCINextStopData> all = sumo::Vehicle::getStops(id, 0);
    int k = find_stop(all, bus_stop, edge_index_, pos);
    if (k < 0) return;
    const libsumo::TraCINextStopData &d = all[static_cast<size_t>(k)];
    /* SUMO takes a new duration as what is left from now on; the stop
     * ends now + left, never earlier than it would have (its until, its
     * duration from the arrival, or the end set here before) */
    double arrival = valid_or_nan(d.arrival), now = sumo::Simulation::getTime();
    if (std::isnan(arrival)) return; /* not there yet */
    std::string key = d.stoppingPlaceID + "@" + d.lane + "@" + number(d.endPos);
    double end = arrival + valid_or_nan(d.duration);
    auto it = g.stop_end.find(handle);
    if (it != g.stop_end.end() && it->second.first == key) end = it->second.second;
    if (!std::isnan(valid_or_nan(d.until)) && d.until > end) end = d.until;
    double want = arrival + duration, left = want - now;
    if (!(want > end) || !(left > 0)) return;
    g.stop_end[handle] = std::make_pair(key, want);
    if (bus_stop != nullptr) {
      sumo::Vehicle::setStop(id, d.stoppingPlaceID, d.endPos, 0, left, d.stopFlags, d.startPos,
                             d.until);
    } else {
      int e = -1, l = -1;
      split_lane(d.lane, &e, &l);
      sumo::Vehicle::setStop(id, edge(e), d.endPos, l, left, d.stopFlags, d.startPos, d.until);
    }
  });
}

/* ---- SUMO's own persons (busca_ptsim) ------------------------------------ */

busca_status busca_sumo_person_add(const char *person_id, const char *stop_id, const char *lines,
                                   const char *destination_stop,
                                   busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_person_add", [&] {
    require_running();
    std::string id = require_str(person_id, "person id");
    std::string stop = require_str(stop_id, "bus stop id");
    std::string line = require_str(lines, "lines");
    std::string dest = require_str(destination_stop, "destination stop");
    std::string lane = sumo::BusStop::getLaneID(stop);
    std::string edge_id = lane.substr(0, lane.rfind('_'));
    double pos = 0.5 * (sumo::BusStop::getStartPos(stop) + sumo::BusStop::getEndPos(stop));
    std::string dest_lane = sumo::BusStop::getLaneID(dest);
    sumo::Person::add(id, edge_id, pos, libsumo::DEPARTFLAG_NOW);
    sumo::Person::appendWaitingStage(id, 0, "waiting", stop);
    sumo::Person::appendDrivingStage(id, dest_lane.substr(0, dest_lane.rfind('_')), line, dest);
  });
}

busca_status busca_sumo_bus_stop_person_count(const char *stop_id, int *n,
                                              busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_bus_stop_person_count", [&] {
    require_running();
    require_out(n, "n");
    *n = sumo::BusStop::getPersonCount(require_str(stop_id, "bus stop id"));
  });
}

busca_status busca_sumo_bus_stop_person_ids(const char *stop_id, int cap, const char **ids, int *n,
                                            busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_bus_stop_person_ids", [&] {
    require_running();
    require_out(n, "n");
    if (cap > 0) require_out(ids, "ids");
    static std::vector<std::string> keep; /* valid until the next call */
    keep = sumo::BusStop::getPersonIDs(require_str(stop_id, "bus stop id"));
    *n = static_cast<int>(keep.size());
    for (int k = 0; k < cap && k < *n; k++) ids[k] = keep[static_cast<size_t>(k)].c_str();
  });
}

busca_status busca_sumo_vehicle_person_ids(int handle, int cap, const char **ids, int *n,
                                           busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_vehicle_person_ids", [&] {
    const std::string &id = vehicle(handle);
    require_out(n, "n");
    if (cap > 0) require_out(ids, "ids");
    static std::vector<std::string> keep; /* valid until the next call */
    keep = sumo::Vehicle::getPersonIDList(id);
    *n = static_cast<int>(keep.size());
    for (int k = 0; k < cap && k < *n; k++) ids[k] = keep[static_cast<size_t>(k)].c_str();
  });
}

busca_status busca_sumo_read_person_number(int n, const int *handles, int *persons,
                                           busca_diag *diag) noexcept {
  return run(diag, "busca_sumo_read_person_number", [&] {
    read_each(n, handles, persons, "persons",
              [](const std::string &id) { return sumo::Vehicle::getPersonNumber(id); });
  });
}

} // extern "C"
