#include "core/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/file_digest.h"
#include "core/file_lock.h"

namespace gso {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("gso_core_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A symbolic link where the temporary file goes (planted, or left by a killed run) is removed: its target
// is never written.
TEST(AtomicFile, ALinkAtTheTemporaryNameIsNotFollowed) {
  const fs::path d = fresh("symlink");
  std::ofstream(d / "victim") << "keep me";
  fs::create_symlink(d / "victim", d / "trace.csv.tmp");
  AtomicFile f((d / "trace.csv").string());
  f.write("data", 4);
  f.commit();
  EXPECT_EQ(read(d / "victim"), "keep me");
  EXPECT_EQ(read(d / "trace.csv"), "data");
  EXPECT_FALSE(fs::exists(d / "trace.csv.tmp"));
}

// The digest kept while writing is the digest of the file read back, so meta.json needs no second read.
TEST(AtomicFile, TheDigestKeptWhileWritingIsTheFilesOwn) {
  const fs::path d = fresh("digest");
  AtomicFile f((d / "trace.csv").string());
  std::string text;
  for (int i = 0; i < 5000; ++i) text += std::to_string(i * 0.37) + ",";
  f.write(text.data(), text.size() / 2);
  f.write(text.data() + text.size() / 2, text.size() - text.size() / 2);
  f.commit();
  const FileDigest kept = f.digest(), read = digestFile((d / "trace.csv").string());
  EXPECT_EQ(kept.bytes, text.size());
  EXPECT_EQ(kept.bytes, read.bytes);
  EXPECT_EQ(kept.fnv1a64, read.fnv1a64);
  EXPECT_EQ(digestFile((d / "trace.csv").string()).fnv1a64.size(), 16u);
  std::ofstream(d / "empty") << "";
  EXPECT_EQ(digestFile((d / "empty").string()).fnv1a64, "cbf29ce484222325") << "FNV-1a 64 of no bytes";
}

TEST(AtomicFile, ConcurrentWritersOfOnePathNeverShareATemporary) {
  const fs::path d = fresh("concurrent");
  std::vector<std::thread> writers;
  for (int k = 0; k < 8; ++k) {
    writers.emplace_back([&, k] {
      for (int i = 0; i < 50; ++i) writeFileAtomically((d / "record.json").string(), std::string(10000, 'a' + k));
    });
  }
  for (auto& t : writers) t.join();
  const std::string text = read(d / "record.json");
  ASSERT_EQ(text.size(), 10000u);
  EXPECT_EQ(text, std::string(10000, text[0])) << "one writer's whole file, never a mix";
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1) << "no temporary left";
}

TEST(AtomicFile, CreateExclusivelyCreatesOnceAndADirectoryIsNamed) {
  const fs::path d = fresh("exclusive");
  EXPECT_TRUE(createFileExclusively((d / "batch.json").string(), "first"));
  EXPECT_FALSE(createFileExclusively((d / "batch.json").string(), "second"));
  EXPECT_EQ(read(d / "batch.json"), "first");
  fs::create_directory(d / "meta.json");
  try {
    removeOldFile((d / "meta.json").string());
    ADD_FAILURE() << "removed a directory";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("meta.json' is a directory where gso keeps a file"));
  }
  struct stat st {};
  ASSERT_EQ(::stat((d / "batch.json").c_str(), &st), 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask) << "a plain file's mode, readable by the group on a cluster";
}

TEST(FileLock, ExcludesAnotherHolderUntilReleased) {
  const fs::path d = fresh("lock");
  auto a = std::make_unique<FileLock>((d / "run-000").string());
  EXPECT_TRUE(a->locked());
  EXPECT_FALSE(FileLock((d / "run-000").string()).locked());
  EXPECT_TRUE(FileLock((d / "run-001").string()).locked());
  a.reset();
  EXPECT_TRUE(FileLock((d / "run-000").string()).locked());
}

}  // namespace
}  // namespace gso
