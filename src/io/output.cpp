#include "swelldem/io/output.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <openssl/evp.h>

#include "swelldem/error.hpp"
#include "swelldem/io/input_file.hpp"
#include "swelldem/io/interrupt.hpp"

namespace fs = std::filesystem;

namespace swelldem::io {
namespace {

constexpr const char* kManifestTag = "# swelldem results folder: the files of one run (the next run replaces them whole)";
constexpr const char* kLockName = ".swelldem-lock";
constexpr const char* kPartialInside = ".swelldem-partial-";
// The file inside every temporary folder swelldem makes: a folder is removed as a leftover only if
// its name is one swelldem makes (the target's prefix, then PID-N) and it holds this file.
constexpr const char* kStagingMarker = ".swelldem-staging";

// A refused name at which swelldem would create its bookkeeping (make_claim names the target).
struct LockRefused {
  std::string why;
};

std::string unique_suffix() {
  static std::atomic<unsigned> counter{0};
  return fmt::format("{}-{}", static_cast<long>(::getpid()), counter++);
}

fs::path resolve(const fs::path& p) {
  fs::path r = fs::weakly_canonical(fs::absolute(p));
  if (r.filename().empty() && r.has_parent_path()) r = r.parent_path();  // "out/"
  return r;
}

// True when `inner` lies strictly below `outer` (both resolved).
bool is_below(const fs::path& inner, const fs::path& outer) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end(); ++o, ++i)
    if (i == inner.end() || *i != *o) return false;
  return i != inner.end();
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

bool is_regular_file_here(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() == fs::file_type::regular;
}

// True when `name` is `prefix` then the PID-N of unique_suffix(), optionally renamed "-interrupted"
// by the interrupt cleanup: the only names of temporary folders swelldem makes.
bool is_made_name(const std::string& name, const std::string& prefix) {
  if (!starts_with(name, prefix)) return false;
  std::string rest = name.substr(prefix.size());
  const std::string interrupted = "-interrupted";
  if (rest.size() > interrupted.size() && rest.compare(rest.size() - interrupted.size(), interrupted.size(), interrupted) == 0)
    rest.resize(rest.size() - interrupted.size());
  const auto dash = rest.find('-');
  auto digits = [](const std::string& t) { return !t.empty() && t.find_first_not_of("0123456789") == std::string::npos; };
  return dash != std::string::npos && digits(rest.substr(0, dash)) && digits(rest.substr(dash + 1));
}

// A temporary folder of swelldem's: a real folder (not a link) of a name it makes, holding its marker.
bool is_made_staging(const fs::path& p, const std::string& prefix) {
  std::error_code ec;
  return is_made_name(p.filename().string(), prefix) && fs::symlink_status(p, ec).type() == fs::file_type::directory &&
         is_regular_file_here(p / kStagingMarker);
}

// The entries swelldem's own bookkeeping makes inside a results folder `dir`.
bool is_bookkeeping(const fs::path& dir, const std::string& top_name) {
  return top_name == kManifestName || top_name == kLockName || is_made_staging(dir / top_name, kPartialInside);
}

[[noreturn]] void refuse(const fs::path& given, TargetKind kind, const std::string& why) {
  throw InputError(fmt::format("output {} '{}': {}", kind == TargetKind::folder ? "folder" : "file", given.string(), why));
}

// ----- the list of a results folder's files -----------------------------------------------------

std::set<std::string> read_manifest(const fs::path& dir) {
  std::set<std::string> names;
  if (!is_regular_file_here(dir / kManifestName)) return names;
  std::ifstream in(dir / kManifestName);
  std::string line;
  if (!in || !std::getline(in, line) || line != kManifestTag) return names;
  while (std::getline(in, line))
    if (!line.empty()) names.insert(line);
  return names;
}

// Every entry below `dir` as a relative generic path, folders with a trailing '/', bookkeeping left out.
std::vector<std::string> list_entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path rel = it->path().lexically_relative(dir);
    if (it.depth() == 0 && is_bookkeeping(dir, rel.string())) {
      it.disable_recursion_pending();
      continue;
    }
    const bool folder = it->symlink_status().type() == fs::file_type::directory;
    out.push_back(rel.generic_string() + (folder ? "/" : ""));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string manifest_text(const std::vector<std::string>& entries) {
  std::string text = std::string(kManifestTag) + "\n";
  for (const auto& e : entries) text += e + "\n";
  return text;
}

// The first entry of an existing folder that no earlier run listed (nullopt: the folder may be replaced).
std::optional<std::string> first_foreign_entry(const fs::path& dir) {
  const auto listed = read_manifest(dir);
  for (const auto& e : list_entries(dir))
    if (listed.count(e) == 0) return e;
  return std::nullopt;
}

// ----- the lock --------------------------------------------------------------------------------

// Opens the lock file without following a link: created new (O_EXCL), or an earlier run's left by a
// SIGKILL, which must be a regular file of one link holding at most a pid. Anything else at that
// name (a symbolic link, a hard link to another file, a FIFO, a file of other content) is refused:
// swelldem writes its pid only into a file it made.
int open_lock_file(const fs::path& path) {
  constexpr int kFlags = O_RDWR | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC;
  int fd = ::open(path.c_str(), kFlags | O_CREAT | O_EXCL, 0644);
  if (fd >= 0 || errno != EEXIST) {
    if (fd < 0) throw std::system_error(errno, std::generic_category(), "cannot create the lock file");
    return fd;
  }
  fd = ::open(path.c_str(), kFlags);
  struct stat st {};
  const bool opened = fd >= 0 && ::fstat(fd, &st) == 0;
  std::array<char, 33> buf{};
  const ssize_t n = opened && S_ISREG(st.st_mode) && st.st_nlink == 1 && st.st_size < 32
                        ? ::pread(fd, buf.data(), buf.size() - 1, 0)
                        : -1;
  const std::string text(buf.data(), n > 0 ? static_cast<std::size_t>(n) : 0);
  const bool a_pid = n >= 0 && text.find_first_not_of("0123456789\n") == std::string::npos;
  if (!a_pid) {
    if (fd >= 0) ::close(fd);
    throw LockRefused{fmt::format("'{}' is not a lock file of swelldem's (a symbolic link, a link to another file or "
                                  "a file of other content); swelldem does not write through it: remove it",
                                  path.string())};
  }
  return fd;
}

// Takes the lock file's flock without waiting; the holder unlinks it at the end. Returns the
// descriptor, or -1 with the holder's pid (0 if unknown) in `holder` when another process has it.
int take_lock(const fs::path& path, long& holder) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = open_lock_file(path);
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      std::array<char, 32> buf{};
      const ssize_t n = ::pread(fd, buf.data(), buf.size() - 1, 0);
      holder = n > 0 ? std::strtol(buf.data(), nullptr, 10) : 0;
      ::close(fd);
      return -1;
    }
    // The holder before us may have unlinked the file between our open and our flock: retry.
    struct stat by_fd {}, by_path {};
    if (::fstat(fd, &by_fd) == 0 && ::lstat(path.c_str(), &by_path) == 0 && by_fd.st_ino == by_path.st_ino &&
        by_fd.st_dev == by_path.st_dev) {
      const std::string pid = fmt::format("{}\n", static_cast<long>(::getpid()));
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) { /* the pid is only for messages */ }
      return fd;
    }
    ::close(fd);
  }
  throw std::runtime_error("cannot take the lock " + path.string());
}

// Folders made for the target's parent, outermost first (removed again if the run fails).
std::vector<fs::path> create_parents(const fs::path& parent) {
  std::vector<fs::path> missing;
  for (fs::path p = parent; !p.empty() && !fs::exists(p); p = p.parent_path()) missing.push_back(p);
  std::reverse(missing.begin(), missing.end());
  for (const auto& p : missing) fs::create_directory(p);
  return missing;
}

}  // namespace

// ----- claim -------------------------------------------------------------------------------------

struct OutputClaim::State {
  fs::path given, target, parent;
  TargetKind kind = TargetKind::folder;
  bool inside = false;  // staging inside the target (the parent is not writable, or the target is the current folder)
  std::vector<fs::path> inputs;
  std::vector<fs::path> made_parents;
  fs::path lock_path;
  int lock_fd = -1;
  bool staged = false;     // an OutputDir or OutputFile writes into it
  bool committed = false;

  ~State();
  void check_inputs() const;
  void check_target();
  void lock();
  void remove_leftovers() const;
  void check_replaceable() const;
  fs::path new_staging_path() const {
    return inside ? target / (kPartialInside + unique_suffix())
                  : parent / fmt::format(".{}.swelldem-partial-{}", target.filename().string(), unique_suffix());
  }
};

OutputClaim::State::~State() {
  InterruptGuard guard;
  if (lock_fd >= 0) {
    ::unlink(lock_path.c_str());
    guard.drop(lock_path);
    ::close(lock_fd);
  }
  if (!committed)
    for (auto p = made_parents.rbegin(); p != made_parents.rend(); ++p) {
      std::error_code ec;
      fs::remove(*p, ec);  // only if still empty
    }
}

void OutputClaim::State::check_inputs() const {
  for (const auto& in : inputs) {
    std::error_code ec;
    if (in.empty() || !fs::exists(in, ec)) continue;  // the reader reports a missing input
    const fs::path r = resolve(in);
    const bool same = r == target || (fs::exists(target, ec) && fs::equivalent(in, target, ec));
    if (same) refuse(given, kind, fmt::format("it is the input '{}'; inputs are never written", in.string()));
    if (is_below(r, target))
      refuse(given, kind,
             fmt::format("it holds the input '{}', and a results folder is replaced whole; choose a folder that "
                         "holds no input (e.g. a new one)",
                         in.string()));
  }
}

void OutputClaim::State::check_target() {
  if (target == target.root_path()) refuse(given, kind, "the root folder cannot be a results folder");

  const fs::path cwd = fs::current_path();
  const auto st = fs::status(target);
  if (kind == TargetKind::file) {
    if (fs::is_directory(st)) refuse(given, kind, "it is a folder; give a file name");
    if (fs::exists(st) && !fs::is_regular_file(st)) refuse(given, kind, "it exists and is not a regular file");
  } else {
    if (fs::exists(st) && !fs::is_directory(st)) refuse(given, kind, "it exists and is not a folder");
    if (is_below(cwd, target))
      refuse(given, kind, "the current folder is inside it, and a results folder is replaced whole");
    inside = fs::exists(st) && (target == cwd || ::access(parent.c_str(), W_OK) != 0);
    if (inside && ::access(target.c_str(), W_OK) != 0) refuse(given, kind, "the folder is not writable");
  }
  if (!fs::exists(parent)) made_parents = create_parents(parent);
  if (!inside && ::access(parent.c_str(), W_OK) != 0)
    refuse(given, kind, fmt::format("cannot write into its folder '{}'", parent.string()));
}

void OutputClaim::State::lock() {
  lock_path = inside ? target / kLockName : parent / fmt::format(".{}.swelldem-lock", target.filename().string());
  InterruptGuard guard;
  long holder = 0;
  lock_fd = take_lock(lock_path, holder);
  if (lock_fd < 0)
    refuse(given, kind,
           fmt::format("another swelldem run{} is writing into it (lock '{}'); wait for it to end or choose another "
                       "output",
                       holder > 0 ? fmt::format(" (pid {})", holder) : "", lock_path.string()));
  guard.add(lock_path);
}

// Holding the lock: any temporary folder of this target is an interrupted or killed run's.
void OutputClaim::State::remove_leftovers() const {
  const std::string name = target.filename().string();
  auto holds_an_input = [&](const fs::path& p) {
    return std::any_of(inputs.begin(), inputs.end(), [&](const fs::path& in) {
      std::error_code ec;
      if (!fs::exists(in, ec)) return false;
      const fs::path r = resolve(in), q = resolve(p);
      return r == q || is_below(r, q);
    });
  };
  // A temporary folder, or an earlier run set aside (holding its list) by a commit that was cut short.
  auto made_by_swelldem = [&](const fs::path& p, const std::string& partial, const std::string& old) {
    std::error_code ec;
    return is_made_staging(p, partial) ||
           (!old.empty() && is_made_name(p.filename().string(), old) &&
            fs::symlink_status(p, ec).type() == fs::file_type::directory && !read_manifest(p).empty());
  };
  auto remove_matching = [&](const fs::path& dir, const std::string& partial, const std::string& old) {
    if (!fs::is_directory(fs::symlink_status(dir))) return;
    std::vector<fs::path> doomed;
    for (const auto& e : fs::directory_iterator(dir))
      if (made_by_swelldem(e.path(), partial, old) && !holds_an_input(e.path()))
        doomed.push_back(e.path());
    for (const auto& p : doomed) fs::remove_all(p);
  };
  remove_matching(parent, "." + name + ".swelldem-partial-", "." + name + ".swelldem-old-");
  if (kind == TargetKind::folder) remove_matching(target, kPartialInside, "");
}

void OutputClaim::State::check_replaceable() const {
  if (kind != TargetKind::folder || !fs::is_directory(target)) return;
  if (const auto foreign = first_foreign_entry(target))
    refuse(given, kind,
           fmt::format("it holds '{}', which no earlier swelldem run wrote there (no {} lists it); a results folder "
                       "is replaced whole, so give a new or empty folder, or remove what is in it",
                       *foreign, kManifestName));
}

namespace {
// A file system allows 255 bytes in a name; swelldem makes names up to 64 bytes longer than the
// target's beside it (".NAME.swelldem-partial-PID-N-interrupted").
void check_name_lengths(const fs::path& given, TargetKind kind) {
  for (const auto& part : given) {
    const std::size_t n = part.string().size();
    const bool last = part == given.filename() || given.filename().empty();
    if (n > 255 || (last && n > 191))
      refuse(given, kind,
             fmt::format("a name in it is {} bytes long; a file system allows 255 bytes in a name, and swelldem makes "
                         "its temporary names beside the output from its name, which may thus have at most 191",
                         n));
  }
}

std::mutex claims_mutex;
std::map<fs::path, std::weak_ptr<OutputClaim::State>>& claims() {
  static auto* m = new std::map<fs::path, std::weak_ptr<OutputClaim::State>>;
  return *m;
}

std::shared_ptr<OutputClaim::State> make_claim(const fs::path& given, TargetKind kind,
                                               const std::vector<fs::path>& inputs) {
  if (given.empty()) refuse(given, kind, "no path given");
  check_name_lengths(given, kind);
  fs::path target;
  try {
    target = resolve(given);
  } catch (const fs::filesystem_error& e) {
    refuse(given, kind, e.code().message());
  }
  const std::lock_guard<std::mutex> lock(claims_mutex);
  if (auto existing = claims()[target].lock()) {
    if (existing->kind != kind || existing->staged) refuse(given, kind, "this run writes it already (twice the same output?)");
    existing->inputs.insert(existing->inputs.end(), inputs.begin(), inputs.end());
    existing->check_inputs();
    return existing;
  }
  auto s = std::make_shared<OutputClaim::State>();
  s->given = given;
  s->target = target;
  s->parent = target.parent_path();
  s->kind = kind;
  s->inputs = inputs;
  try {
    s->check_inputs();
    s->check_target();
    s->lock();
    s->remove_leftovers();
    s->check_replaceable();
  } catch (const LockRefused& e) {
    refuse(given, kind, e.why);
  } catch (const fs::filesystem_error& e) {
    refuse(given, kind, e.code().message() + (e.path1().empty() ? "" : " ('" + e.path1().string() + "')"));
  } catch (const std::system_error& e) {
    refuse(given, kind, e.what());
  }
  claims()[target] = s;
  return s;
}

// Creates a staging folder registered for the interrupt cleanup.
fs::path make_staging(OutputClaim::State& claim) {
  claim.staged = true;
  InterruptGuard guard;
  const fs::path staging = claim.new_staging_path();
  guard.add(staging);
  std::error_code ec;
  if (!fs::create_directory(staging, ec) || ec) {
    guard.drop(staging);
    refuse(claim.given, claim.kind, fmt::format("cannot create the temporary folder '{}': {}", staging.string(),
                                                ec ? ec.message() : "it exists"));
  }
  try {
    write_file_atomic(staging / kStagingMarker,
                      fmt::format("swelldem's temporary folder for '{}' (pid {}); the next run into it removes it\n",
                                  claim.target.string(), static_cast<long>(::getpid())));
  } catch (const WriteError& e) {
    fs::remove_all(staging, ec);
    guard.drop(staging);
    refuse(claim.given, claim.kind, fmt::format("cannot write into its folder: {}", e.code().message()));
  }
  return staging;
}

void remove_staging(const fs::path& staging) {
  InterruptGuard guard;
  std::error_code ec;
  fs::remove_all(staging, ec);
  guard.drop(staging);
}
}  // namespace

OutputClaim::OutputClaim(const fs::path& target, TargetKind kind, const std::vector<fs::path>& inputs)
    : state_(make_claim(target, kind, inputs)) {}

const fs::path& OutputClaim::target() const { return state_->target; }

// ----- plain files -------------------------------------------------------------------------------

WriteError::WriteError(const fs::path& path, std::error_code code, const std::string& reason)
    : InputError(fmt::format("cannot write '{}': {}", path.string(), reason.empty() ? code.message() : reason)),
      code_(code) {}

namespace {
// Creates a new file under a temporary name beside `path` (never through a link: O_EXCL and
// O_NOFOLLOW; a name taken is skipped for the next one) and returns its descriptor and name.
std::pair<int, fs::path> create_temporary_beside(const fs::path& path) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const fs::path tmp = dir / fmt::format(".{}.tmp-{}", path.filename().string(), unique_suffix());
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) return {fd, tmp};
    if (errno != EEXIST) throw std::system_error(errno, std::generic_category(), "cannot create the file");
  }
  throw std::system_error(EEXIST, std::generic_category(), "cannot create the file");
}

// Every byte written, then the file closed: a short write, a full disk or a failed close is an error.
void write_all_and_close(int fd, std::string_view content) {
  std::size_t done = 0;
  int error = 0;
  while (done < content.size() && error == 0) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n > 0)
      done += static_cast<std::size_t>(n);
    else if (n < 0 && errno != EINTR)
      error = errno;
    else if (n == 0)
      error = EIO;
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) throw std::system_error(error, std::generic_category(), "cannot write the file");
}
}  // namespace

void write_file_atomic(const fs::path& path, std::string_view content) {
  try {
    const auto [fd, tmp] = create_temporary_beside(path);
    try {
      write_all_and_close(fd, content);
    } catch (...) {
      ::unlink(tmp.c_str());
      throw;
    }
    fs::rename(tmp, path);
  } catch (const std::system_error& e) {
    throw WriteError(path, e.code());
  }
}

namespace {
// The hex digest of a SHA-256 context fed by `feed(update)`, update(data, size) adding bytes.
template <class Feed>
std::string sha256_hex(const Feed& feed) {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  feed([ctx](const char* data, std::size_t size) { EVP_DigestUpdate(ctx, data, size); });
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int len = 0;
  EVP_DigestFinal_ex(ctx, md.data(), &len);
  EVP_MD_CTX_free(ctx);
  std::string hex;
  for (unsigned i = 0; i < len; ++i) hex += fmt::format("{:02x}", md[i]);
  return hex;
}
}  // namespace

std::string sha256_file(const fs::path& path) {
  require_regular_file(path, "input file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(Location{path.string(), 0, 0, ""}, "cannot open the file for hashing");
  bool read_error = false;
  const std::string hex = sha256_hex([&](const auto& update) {
    std::array<char, 1 << 16> buf{};
    while (in) {
      in.read(buf.data(), buf.size());
      update(buf.data(), static_cast<std::size_t>(in.gcount()));
    }
    read_error = in.bad();
  });
  if (read_error) throw InputError(Location{path.string(), 0, 0, ""}, "read error while hashing");
  return hex;
}

std::string sha256_bytes(std::string_view bytes) {
  return sha256_hex([&](const auto& update) { update(bytes.data(), bytes.size()); });
}

// ----- results folder ----------------------------------------------------------------------------

OutputDir::OutputDir(const fs::path& destination, const std::vector<fs::path>& inputs)
    : claim_(make_claim(destination, TargetKind::folder, inputs)), staging_(make_staging(*claim_)) {}

OutputDir::~OutputDir() {
  if (!committed_) remove_staging(staging_);
}

fs::path OutputDir::path(const std::string& name) const { return staging_ / name; }

void OutputDir::write(const std::string& name, std::string_view content) const {
  try {
    write_file_atomic(staging_ / name, content);
  } catch (const WriteError& e) {
    throw WriteError(claim_->given / name, e.code());  // the user's name, not the temporary one
  }
}

const fs::path& OutputDir::destination() const { return claim_->target; }

namespace {

// Swaps two paths in one step; false if the file system cannot (the caller falls back to two renames).
bool exchange(const fs::path& a, const fs::path& b) {
  return ::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0;
}

void commit_beside(const OutputClaim::State& c, const fs::path& staging, InterruptGuard& guard) {
  if (!fs::exists(c.target)) {
    fs::rename(staging, c.target);
    guard.drop(staging);
    return;
  }
  if (exchange(staging, c.target)) {  // `staging` now names the earlier run
    fs::remove_all(staging);
    guard.drop(staging);
    return;
  }
  const fs::path old = c.parent / fmt::format(".{}.swelldem-old-{}", c.target.filename().string(), unique_suffix());
  guard.add(old);
  fs::rename(c.target, old);
  fs::rename(staging, c.target);
  guard.drop(staging);
  fs::remove_all(old);
  guard.drop(old);
}

// Only the target is writable: its old entries go, the staged ones come in. While this runs, the list
// names both runs' files, so a folder cut short by a SIGKILL is still recognised (and replaced) as swelldem's.
void commit_inside(const OutputClaim::State& c, const fs::path& staging, const std::vector<std::string>& entries) {
  std::set<std::string> both = read_manifest(c.target);
  both.insert(entries.begin(), entries.end());
  write_file_atomic(c.target / kManifestName, manifest_text({both.begin(), both.end()}));
  std::vector<fs::path> old_entries, new_entries;
  for (const auto& e : fs::directory_iterator(c.target))
    if (!is_bookkeeping(c.target, e.path().filename().string())) old_entries.push_back(e.path());
  for (const auto& e : fs::directory_iterator(staging))
    if (e.path().filename() != kManifestName && e.path().filename() != kStagingMarker) new_entries.push_back(e.path());
  for (const auto& p : old_entries) fs::remove_all(p);
  for (const auto& p : new_entries) fs::rename(p, c.target / p.filename());
  fs::rename(staging / kManifestName, c.target / kManifestName);
}

}  // namespace

void OutputDir::commit() {
  InterruptGuard guard;  // an interrupt waits until the folder is in place
  const OutputClaim::State& c = *claim_;
  try {
    c.check_replaceable();  // again: someone may have put a file there since the claim
    std::vector<std::string> entries = list_entries(staging_);
    entries.erase(std::remove(entries.begin(), entries.end(), std::string(kStagingMarker)), entries.end());
    write_file_atomic(staging_ / kManifestName, manifest_text(entries));
    if (c.inside) {
      commit_inside(c, staging_, entries);
      fs::remove_all(staging_);
      guard.drop(staging_);
    } else {
      fs::remove(staging_ / kStagingMarker);
      commit_beside(c, staging_, guard);
    }
  } catch (const fs::filesystem_error& e) {
    throw std::runtime_error(fmt::format("cannot move the results into '{}': {}", c.given.string(), e.what()));
  }
  committed_ = true;
  claim_->committed = true;
}

bool OutputDir::target_holds_complete_run() const {
  const auto listed = read_manifest(claim_->target);
  return !listed.empty() && listed.count(kIncompleteName) == 0;
}

// ----- one result file ---------------------------------------------------------------------------

OutputFile::OutputFile(const fs::path& destination, const std::vector<fs::path>& inputs)
    : claim_(make_claim(destination, TargetKind::file, inputs)), staging_(make_staging(*claim_)) {}

OutputFile::~OutputFile() {
  if (!committed_) remove_staging(staging_);
}

fs::path OutputFile::path() const { return staging_ / claim_->target.filename(); }

void OutputFile::write(std::string_view content) const {
  try {
    write_file_atomic(path(), content);
  } catch (const WriteError& e) {
    throw WriteError(claim_->given, e.code());
  }
}

const fs::path& OutputFile::destination() const { return claim_->target; }

void OutputFile::commit() {
  InterruptGuard guard;
  try {
    fs::rename(path(), claim_->target);
    fs::remove_all(staging_);
    guard.drop(staging_);
  } catch (const fs::filesystem_error& e) {
    throw std::runtime_error(fmt::format("cannot move the result into '{}': {}", claim_->given.string(), e.what()));
  }
  committed_ = true;
  claim_->committed = true;
}

}  // namespace swelldem::io
