// Tests for include/swelldem/io/output.hpp: a results folder is staged and moved into place whole,
// holds exactly one run's files, replaces only an earlier run's folder, never touches an input, and
// clears a killed run's leftovers; single files follow the same rules.
#include "swelldem/io/output.hpp"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "support/cli.hpp"
#include "swelldem/error.hpp"

namespace swelldem::io {
namespace {
namespace fs = std::filesystem;
using test::scratch_dir;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// Every entry of a folder, recursively, as sorted relative paths.
std::set<std::string> tree(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.insert(e.path().lexically_relative(dir).string());
  return names;
}

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// FIPS 180-2's test vector for "abc", and the empty message; a file of the same bytes hashes alike.
TEST(Sha256, BytesAndFileGiveTheStandardDigests) {
  EXPECT_EQ(io::sha256_bytes("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(io::sha256_bytes(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  const auto dir = test::scratch_dir("sha256");
  std::ofstream(dir / "abc.txt", std::ios::binary) << "abc";
  EXPECT_EQ(io::sha256_file(dir / "abc.txt"), io::sha256_bytes("abc"));
}

TEST(OutputDir, StagesBesideTheTargetAndMovesItWhole) {
  const auto dir = scratch_dir("output_stage");
  {
    OutputDir out(dir / "run");
    out.write("a.csv", "1\n");
    EXPECT_FALSE(fs::exists(dir / "run"));  // nothing at the target before the commit
    // The staging folder and the lock sit beside the target, clearly named.
    const auto entries = tree(dir);
    EXPECT_TRUE(std::any_of(entries.begin(), entries.end(),
                            [](const std::string& n) { return n.rfind(".run.swelldem-partial-", 0) == 0; }));
    EXPECT_TRUE(entries.count(".run.swelldem-lock"));
    fs::create_directories(out.path("vtk"));
    out.write("vtk/p0.vtk", "v\n");
    out.commit();
  }
  EXPECT_EQ(tree(dir), (std::set<std::string>{"run", "run/.swelldem-files", "run/a.csv", "run/vtk", "run/vtk/p0.vtk"}));
  EXPECT_EQ(read(dir / "run" / kManifestName).substr(read(dir / "run" / kManifestName).find('\n') + 1),
            "a.csv\nvtk/\nvtk/p0.vtk\n");
}

TEST(OutputDir, ARerunReplacesTheEarlierRunWhole) {
  const auto dir = scratch_dir("output_rerun");
  {
    OutputDir out(dir / "run");
    out.write("curve.csv", "old\n");
    out.write("INCOMPLETE", "stopped\n");
    fs::create_directories(out.path("vtk"));
    out.write("vtk/p0.vtk", "v\n");
    out.commit();
  }
  {
    OutputDir out(dir / "run");
    out.write("curve.csv", "new\n");
    out.commit();
  }
  EXPECT_EQ(tree(dir), (std::set<std::string>{"run", "run/.swelldem-files", "run/curve.csv"}));
  EXPECT_EQ(read(dir / "run" / "curve.csv"), "new\n");
  // An earlier run's folder from which the user deleted a file is still replaced.
  fs::remove(dir / "run" / "curve.csv");
  OutputDir again(dir / "run");
  again.write("b", "b");
  again.commit();
  EXPECT_TRUE(fs::exists(dir / "run" / "b"));
}

TEST(OutputDir, AFailedRunLeavesNothing) {
  const auto dir = scratch_dir("output_failed");
  {
    OutputDir out(dir / "made" / "for" / "run");
    out.write("a", "a");
  }  // no commit: an exception went past it
  EXPECT_TRUE(tree(dir).empty());  // neither the staging folder, the lock nor the parents it made
  {
    OutputDir out(dir / "run");
    out.write("a", "1");
    out.commit();
  }
  {
    OutputDir out(dir / "run");
    out.write("a", "2");
  }
  EXPECT_EQ(read(dir / "run" / "a"), "1");  // the earlier run is untouched
  EXPECT_EQ(tree(dir), (std::set<std::string>{"run", "run/.swelldem-files", "run/a"}));
}

TEST(OutputDir, RefusesAFolderItDidNotMake) {
  const auto dir = scratch_dir("output_foreign");
  fs::create_directories(dir / "mine");
  put(dir / "mine" / "notes.txt", "keep me");
  const auto why = refusal([&] { OutputDir out(dir / "mine"); });
  EXPECT_NE(why.find("'notes.txt'"), std::string::npos) << why;
  EXPECT_EQ(read(dir / "mine" / "notes.txt"), "keep me");
  // A file added to an earlier run's folder makes it the user's too.
  {
    OutputDir out(dir / "run");
    out.write("a", "a");
    out.commit();
  }
  put(dir / "run" / "extra", "x");
  EXPECT_NE(refusal([&] { OutputDir out(dir / "run"); }).find("'extra'"), std::string::npos);
  // A forged list naming a file is not enough without the list's first line.
  fs::create_directories(dir / "forged");
  put(dir / "forged" / kManifestName, "notes.txt\n");
  put(dir / "forged" / "notes.txt", "x");
  EXPECT_NE(refusal([&] { OutputDir out(dir / "forged"); }), "");
  // An empty folder is fine; a file is not a folder.
  fs::create_directories(dir / "empty");
  OutputDir ok(dir / "empty");
  put(dir / "plain", "x");
  EXPECT_NE(refusal([&] { OutputDir out(dir / "plain"); }).find("not a folder"), std::string::npos);
}

TEST(OutputDir, NeverHoldsAnInput) {
  const auto dir = scratch_dir("output_inputs");
  fs::create_directories(dir / "Z" / "deep");
  put(dir / "Z" / "deep" / "scene.toml", "force = 1.0\n");
  const fs::path input = dir / "Z" / "deep" / "scene.toml";
  for (const fs::path& target : {dir / "Z" / "deep", dir / "Z", dir / "Z" / "deep" / "..", dir / "Z" / "." / "deep"}) {
    const auto why = refusal([&] { OutputDir out(target, {input}); });
    EXPECT_NE(why.find("holds the input"), std::string::npos) << target << ": " << why;
  }
  EXPECT_NE(refusal([&] { OutputDir out(input, {input}); }).find("is the input"), std::string::npos);
  // Through a symbolic link to the input's folder.
  fs::create_directory_symlink(dir / "Z", dir / "link");
  EXPECT_NE(refusal([&] { OutputDir out(dir / "link", {input}); }).find("holds the input"), std::string::npos);
  EXPECT_EQ(read(input), "force = 1.0\n");
  // A folder beside the input is fine.
  OutputDir out(dir / "Z" / "run", {input});
  out.write("a", "a");
  out.commit();
  EXPECT_EQ(read(input), "force = 1.0\n");
}

TEST(OutputDir, TheCurrentFolderIsStagedInside) {
  const auto dir = scratch_dir("output_cwd");
  const fs::path before = fs::current_path();
  fs::current_path(dir);
  {
    OutputDir out(".");
    out.write("a", "1");
    const auto entries = tree(dir);
    EXPECT_TRUE(std::any_of(entries.begin(), entries.end(),
                            [](const std::string& n) { return n.rfind(".swelldem-partial-", 0) == 0; }));
    out.commit();
  }
  {
    OutputDir out(".");
    out.write("b", "2");
    out.commit();
  }
  EXPECT_EQ(tree(dir), (std::set<std::string>{".swelldem-files", "b"}));
  EXPECT_EQ(fs::current_path(), dir);  // the folder itself was not replaced
  fs::create_directories(dir / "sub");
  fs::current_path(dir / "sub");
  const auto why = refusal([&] { OutputDir out(".."); });
  fs::current_path(before);
  EXPECT_NE(why.find("the current folder is inside it"), std::string::npos) << why;
}

TEST(OutputDir, AKilledRunsLeftoversAreRemovedByTheNextRun) {
  const auto dir = scratch_dir("output_leftovers");
  fs::create_directories(dir / ".run.swelldem-partial-999999-0" / "vtk");
  put(dir / ".run.swelldem-partial-999999-0" / "curve.csv", "half");
  put(dir / ".run.swelldem-partial-999999-0" / ".swelldem-staging", "swelldem's temporary folder");
  put(dir / ".run.swelldem-lock", "999999\n");  // no process holds its flock any more
  put(dir / ".other.swelldem-partial-1-0", "another target's: kept");
  {
    OutputDir out(dir / "run");
    out.write("a", "a");
    out.commit();
  }
  EXPECT_EQ(tree(dir), (std::set<std::string>{".other.swelldem-partial-1-0", "run", "run/.swelldem-files", "run/a"}));
}

// Only names swelldem makes (the target's prefix, PID-N, a real folder holding its marker) are
// removed as leftovers: a folder of the user's that merely begins like one stays, and so does a
// symbolic link at such a name and what it points to.
TEST(OutputDir, RemovesOnlyTheTemporaryFoldersItMade) {
  const auto dir = scratch_dir("output_leftovers_foreign");
  for (const char* name : {".run.swelldem-partial-mine", ".run.swelldem-partial-backup", ".run.swelldem-partial-7-1",
                           ".run.swelldem-old-mine"}) {
    fs::create_directories(dir / name);
    put(dir / name / "keep.txt", "the user's");
  }
  fs::create_directories(dir / "elsewhere");
  put(dir / "elsewhere" / ".swelldem-staging", "planted");
  put(dir / "elsewhere" / "keep.txt", "the user's");
  fs::create_directory_symlink(dir / "elsewhere", dir / ".run.swelldem-partial-8-0");
  fs::create_directory_symlink(dir / "elsewhere", dir / ".run.swelldem-old-8-0");
  {
    OutputDir out(dir / "run");
    out.write("a", "a");
    out.commit();
  }
  for (const char* name : {".run.swelldem-partial-mine", ".run.swelldem-partial-backup", ".run.swelldem-partial-7-1",
                           ".run.swelldem-old-mine", "elsewhere"})
    EXPECT_EQ(read(dir / name / "keep.txt"), "the user's") << name;
  EXPECT_TRUE(fs::is_symlink(dir / ".run.swelldem-partial-8-0"));
  EXPECT_TRUE(fs::is_symlink(dir / ".run.swelldem-old-8-0"));
  // A link inside the results folder at a temporary folder's name is an entry no run listed.
  fs::create_directory_symlink(dir / "elsewhere", dir / "run" / ".swelldem-partial-8-0");
  EXPECT_NE(refusal([&] { OutputDir again(dir / "run"); }).find(".swelldem-partial-8-0"), std::string::npos);
  EXPECT_TRUE(fs::is_symlink(dir / "run" / ".swelldem-partial-8-0"));
  fs::remove(dir / "run" / ".swelldem-partial-8-0");
  // A link at the list's name does not make a folder swelldem's: it is refused as holding foreign entries.
  fs::create_directories(dir / "mine");
  put(dir / "mine" / "keep.txt", "the user's");
  put(dir / "fake-list", "# swelldem results folder: the files of one run (the next run replaces them whole)\nkeep.txt\n");
  fs::create_symlink(dir / "fake-list", dir / "mine" / ".swelldem-files");
  EXPECT_NE(refusal([&] { OutputDir over(dir / "mine"); }).find("keep.txt"), std::string::npos);
  EXPECT_EQ(read(dir / "mine" / "keep.txt"), "the user's");
  // Inside a results folder, such a folder is the user's: the folder is refused, not emptied.
  fs::create_directories(dir / "run" / ".swelldem-partial-mine");
  put(dir / "run" / ".swelldem-partial-mine" / "keep.txt", "the user's");
  EXPECT_NE(refusal([&] { OutputDir again(dir / "run"); }).find(".swelldem-partial-mine"), std::string::npos);
  EXPECT_EQ(read(dir / "run" / ".swelldem-partial-mine" / "keep.txt"), "the user's");
}

// A link planted at the lock's name (beside the target, or inside it when staging there) is never
// written through: the run is refused and the file it points to keeps its bytes. A hard link or a
// file of other content at that name is refused alike.
TEST(OutputDir, NeverWritesThroughALinkAtTheLocksName) {
  const auto dir = scratch_dir("output_lock_links");
  put(dir / "victim.txt", "precious");
  fs::create_symlink(dir / "victim.txt", dir / ".run.swelldem-lock");
  EXPECT_NE(refusal([&] { OutputDir out(dir / "run"); }).find("not a lock file"), std::string::npos);
  fs::remove(dir / ".run.swelldem-lock");
  fs::create_hard_link(dir / "victim.txt", dir / ".run.swelldem-lock");
  EXPECT_NE(refusal([&] { OutputDir out(dir / "run"); }).find("not a lock file"), std::string::npos);
  fs::remove(dir / ".run.swelldem-lock");
  put(dir / ".run.swelldem-lock", "notes of mine\n");
  EXPECT_NE(refusal([&] { OutputFile out(dir / "run"); }).find("not a lock file"), std::string::npos);
  EXPECT_EQ(read(dir / ".run.swelldem-lock"), "notes of mine\n");
  fs::remove(dir / ".run.swelldem-lock");
  fs::create_directories(dir / "here");
  fs::create_symlink(dir / "victim.txt", dir / "here" / ".swelldem-lock");
  const fs::path before = fs::current_path();
  fs::current_path(dir / "here");
  const auto why = refusal([&] { OutputDir out("."); });
  fs::current_path(before);
  EXPECT_NE(why.find("not a lock file"), std::string::npos) << why;
  EXPECT_EQ(read(dir / "victim.txt"), "precious");
}

// The one writer creates its temporary file new: a link planted at a temporary name it would use
// is skipped, never written through.
TEST(WriteFileAtomic, NeverWritesThroughALinkAtATemporaryName) {
  const auto dir = scratch_dir("output_writer_links");
  put(dir / "victim.txt", "precious");
  for (int n = 0; n < 500; ++n)
    fs::create_symlink(dir / "victim.txt", dir / fmt::format(".f.tmp-{}-{}", static_cast<long>(::getpid()), n));
  write_file_atomic(dir / "f", "mine");
  EXPECT_EQ(read(dir / "f"), "mine");
  EXPECT_EQ(read(dir / "victim.txt"), "precious");
}

// A write cut short (here by a file size limit, as a full disk would) throws WriteError naming the
// file and leaves neither it nor a temporary file.
TEST(WriteFileAtomic, AShortWriteIsAnErrorAndLeavesNothing) {
  const auto dir = scratch_dir("output_writer_short");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const struct rlimit limit{100, 100};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    bool refused = false;
    try {
      write_file_atomic(dir / "big.csv", std::string(1000, 'x'));
    } catch (const WriteError& e) {
      refused = std::string(e.what()).find("big.csv") != std::string::npos;
    }
    ::_exit(refused ? 0 : 1);
  }
  int status = -1;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_TRUE(tree(dir).empty());
}

TEST(OutputDir, RefusesANameTooLongForItsTemporaryNames) {
  const auto dir = scratch_dir("output_long_name");
  const auto why = refusal([&] { OutputDir out(dir / std::string(300, 'r')); });
  EXPECT_NE(why.find("300 bytes long"), std::string::npos) << why;
  EXPECT_NE(refusal([&] { OutputDir out(dir / std::string(300, 'd') / "run"); }).find("300 bytes long"), std::string::npos);
  EXPECT_TRUE(tree(dir).empty());
}

TEST(OutputClaim, AnOutputDirJoinsItsClaimOnce) {
  const auto dir = scratch_dir("output_claim");
  const OutputClaim claim(dir / "run", TargetKind::folder);
  {
    OutputDir out(dir / "run");
    out.write("a", "a");
    EXPECT_NE(refusal([&] { OutputDir twice(dir / "run"); }).find("writes it already"), std::string::npos);
    out.commit();
  }
  EXPECT_TRUE(fs::exists(dir / ".run.swelldem-lock"));  // held until the claim ends
}

TEST(OutputFile, ReplacesAFileButNeverAnInput) {
  const auto dir = scratch_dir("output_file");
  {
    OutputFile out(dir / "sub" / "curve.csv");
    put(out.path(), "1\n");
    EXPECT_FALSE(fs::exists(dir / "sub" / "curve.csv"));
    out.commit();
  }
  {
    OutputFile out(dir / "sub" / "curve.csv");
    out.write("2\n");
    out.commit();
  }
  EXPECT_EQ(tree(dir), (std::set<std::string>{"sub", "sub/curve.csv"}));
  EXPECT_EQ(read(dir / "sub" / "curve.csv"), "2\n");
  put(dir / "in.toml", "x");
  EXPECT_NE(refusal([&] { OutputFile out(dir / "sub" / ".." / "in.toml", {dir / "in.toml"}); }).find("is the input"),
            std::string::npos);
  fs::create_hard_link(dir / "in.toml", dir / "hard.toml");
  EXPECT_NE(refusal([&] { OutputFile out(dir / "hard.toml", {dir / "in.toml"}); }).find("is the input"),
            std::string::npos);
  EXPECT_NE(refusal([&] { OutputFile out(dir / "sub"); }).find("is a folder"), std::string::npos);
  EXPECT_EQ(read(dir / "in.toml"), "x");
}

TEST(Sha256File, RefusesAFolder) {
  const auto dir = scratch_dir("output_sha");
  EXPECT_NE(refusal([&] { sha256_file(dir); }).find("it is a directory, not a file"), std::string::npos);
  put(dir / "f", "abc");
  EXPECT_EQ(sha256_file(dir / "f"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");  // FIPS 180-2
}

}  // namespace
}  // namespace swelldem::io
