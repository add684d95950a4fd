// The faultfs shim on its own (tests/support/faultfs/FaultFs.cc): a folder of 3 pages fills up
// as a tmpfs of 12k does, whatever the way a program writes (write, writev, stdio, ofstream);
// a read-only folder refuses every change with EROFS; nothing outside the folder is touched.
#include <Commands.h>
#include <Files.h>

#include <gtest/gtest.h>

#include <fstream>

using namespace sph::test;
namespace fs = std::filesystem;

namespace {

/// The probe's output for `WAY PATH ARG` with the shim limiting @a root (pages, or "ro").
std::string probe(const fs::path& root, const std::string& limit, const std::string& way,
                  const fs::path& path, const std::string& arg = "") {
    const std::string env = limit == "ro" ? "SPH_FAULTFS_RO=1" : "SPH_FAULTFS_PAGES=" + limit;
    const CommandResult r =
        runShell("env LD_PRELOAD=" + quote(SPH_FAULTFS_LIB) + " SPH_FAULTFS_ROOT=" +
                 quote(root.string()) + " " + env + " " + quote(SPH_FAULTFS_PROBE) + " " + way +
                 " " + quote(path.string()) + (arg.empty() ? "" : " " + quote(arg)));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return r.out;
}

void writeBytes(const fs::path& p, std::size_t n) {
    std::ofstream(p, std::ios::binary) << std::string(n, 'y');
}

} // namespace

TEST(FaultFs, AWriteStoresWhatFitsThenTheDiskIsFull) {
    const fs::path dir = scratchDir("faultfs_write");
    EXPECT_EQ(probe(dir, "3", "write", dir / "a", "20000"), "write: 12288 ok\nagain: -1 ENOSPC\n");
    EXPECT_EQ(fs::file_size(dir / "a"), 12288u);
}

TEST(FaultFs, OtherFilesTakeTheirWholePages) {
    const fs::path dir = scratchDir("faultfs_others");
    fs::create_directories(dir / "sub");
    writeBytes(dir / "sub" / "old", 5000); // 2 pages: 1 left
    EXPECT_EQ(probe(dir, "3", "writev", dir / "a", "6000"), "writev: 4096 ok\nagain: -1 ENOSPC\n");
    // A file that fits is written whole.
    fs::remove(dir / "a");
    EXPECT_EQ(probe(dir, "3", "write", dir / "b", "4000"), "write: 4000 ok\nagain: 1 ok\n");
}

TEST(FaultFs, StdioAndOfstreamSeeTheFullDisk) {
    const fs::path dir = scratchDir("faultfs_stdio");
    EXPECT_EQ(probe(dir, "2", "fwrite", dir / "f", "9000"), "fwrite: 8192 ENOSPC\nferror: 1 ok\n");
    EXPECT_EQ(fs::file_size(dir / "f"), 8192u);
    fs::remove(dir / "f");
    EXPECT_EQ(probe(dir, "2", "ofstream", dir / "o", "9000"), "ofstream: -1 ok\n");
    EXPECT_EQ(probe(dir, "3", "ofstream", dir / "p", "3000"), "ofstream: 0 ok\n");
}

TEST(FaultFs, AReadOnlyFolderRefusesEveryChange) {
    const fs::path dir = scratchDir("faultfs_ro");
    writeBytes(dir / "kept", 10);
    EXPECT_EQ(probe(dir, "ro", "open", dir / "new"), "open: -1 EROFS\n");
    EXPECT_EQ(probe(dir, "ro", "open", dir / "kept"), "open: -1 EROFS\n");
    EXPECT_EQ(probe(dir, "ro", "read", dir / "kept"), "read: 0 ok\n");
    EXPECT_EQ(probe(dir, "ro", "fwrite", dir / "kept", "5"), "fopen: -1 EROFS\n");
    EXPECT_EQ(probe(dir, "ro", "mkdir", dir / "sub"), "mkdir: -1 EROFS\n");
    EXPECT_EQ(probe(dir, "ro", "rename", dir / "kept", (dir / "moved").string()),
              "rename: -1 EROFS\n");
    EXPECT_EQ(probe(dir, "ro", "unlink", dir / "kept"), "unlink: -1 EROFS\n");
    // Relative and dotted paths name the same folder.
    const fs::path dotted = dir / "sub" / ".." / "new2";
    EXPECT_EQ(probe(dir, "ro", "open", dotted), "open: -1 EROFS\n");
    EXPECT_TRUE(fs::exists(dir / "kept"));
    EXPECT_FALSE(fs::exists(dir / "new"));
    EXPECT_EQ(fs::file_size(dir / "kept"), 10u);
}

TEST(FaultFs, NothingOutsideTheFolderIsTouched) {
    const fs::path dir = scratchDir("faultfs_outside");
    fs::create_directories(dir / "small");
    fs::create_directories(dir / "smaller"); // a sibling whose name starts with the folder's
    EXPECT_EQ(probe(dir / "small", "1", "write", dir / "smaller" / "a", "20000"),
              "write: 20000 ok\nagain: 1 ok\n");
    EXPECT_EQ(probe(dir / "small", "ro", "mkdir", dir / "sub"), "mkdir: 0 ok\n");
}
