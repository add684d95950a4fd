// Mesh names, frame numbers, --frames ranges, and the frame files that folders and patterns
// name.
#include <surfacing/Errors.h>
#include <surfacing/FrameNames.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

using namespace sph::surfacing;

TEST(FrameNames, MeshIsNamedAfterTheFrame) {
    EXPECT_EQ("meshes/dam_0007.ply", meshPathFor("frames/dam_0007.vdb", "meshes", MeshFormat::Ply));
    EXPECT_EQ("out/dam_0007.obj", meshPathFor("/abs/frames/dam_0007.vdb", "out", MeshFormat::Obj));
    EXPECT_EQ("m/a.b.ply", meshPathFor("a.b.vdb", "m", MeshFormat::Ply));
}

TEST(FrameNames, FrameNumberIsTheLastRunOfDigits) {
    EXPECT_EQ(7, frameNumber("frames/dam_0007.vdb"));
    EXPECT_EQ(2, frameNumber("frame12_v2.vdb"));
    EXPECT_EQ(120, frameNumber("x/120.vdb"));
    EXPECT_FALSE(frameNumber("frames9/dam.vdb").has_value());
}

TEST(FrameNames, ParsesRanges) {
    const FrameRange r = parseFrameRange("3-10");
    EXPECT_EQ(3, r.first);
    EXPECT_EQ(10, r.last);
    EXPECT_EQ(5, parseFrameRange("5").first);
    EXPECT_EQ(5, parseFrameRange("5").last);
    for (const char* bad : {"", "-", "a-b", "3-", "-3", "10-3", "1-2-3", "1.5"}) {
        EXPECT_THROW(parseFrameRange(bad), SettingsError) << bad;
    }
}

TEST(FrameNames, SelectsByNumberOrPosition) {
    const std::vector<std::string> frames = {"f_0003.vdb", "f_0001.vdb", "f_0002.vdb", "last.vdb"};
    EXPECT_EQ((std::vector<std::size_t>{0, 1, 2, 3}), selectFrames(frames, std::nullopt));
    EXPECT_EQ((std::vector<std::size_t>{1, 2}), selectFrames(frames, parseFrameRange("1-2")));
    // "last.vdb" has no number: it counts as position 3.
    EXPECT_EQ((std::vector<std::size_t>{0, 3}), selectFrames(frames, parseFrameRange("3")));
}

TEST(FrameNames, FoldersAndPatternsExpandInFrameOrder) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() /
                         ("sph_frame_names_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "sub.vdb"); // a folder with a frame's extension is not one
    for (const char* name : {"dam_0010.vdb", "dam_0002.vdb", "dam_0001.vdb", "dam_12.vdb",
                             "dam_0003.ply", "notes.txt", "other_0001.vdb"})
        std::ofstream(dir / name) << "x";
    using sph::surfacing::expandFrameArguments;
    const std::string d = dir.string() + "/";
    // A folder: its .vdb files by frame number, then name.
    EXPECT_EQ(expandFrameArguments({dir.string()}),
              (std::vector<std::string>{d + "dam_0001.vdb", d + "other_0001.vdb", d + "dam_0002.vdb",
                                        d + "dam_0010.vdb", d + "dam_12.vdb"}));
    // {}: any number of digits; %04d: exactly four; by number.
    EXPECT_EQ(expandFrameArguments({d + "dam_{}.vdb"}),
              (std::vector<std::string>{d + "dam_0001.vdb", d + "dam_0002.vdb", d + "dam_0010.vdb",
                                        d + "dam_12.vdb"}));
    EXPECT_EQ(expandFrameArguments({d + "dam_%04d.vdb"}),
              (std::vector<std::string>{d + "dam_0001.vdb", d + "dam_0002.vdb", d + "dam_0010.vdb"}));
    // Files stay as given, in the order given, missing ones too (reported when read).
    EXPECT_EQ(expandFrameArguments({d + "dam_0010.vdb", d + "gone_0001.vdb"}),
              (std::vector<std::string>{d + "dam_0010.vdb", d + "gone_0001.vdb"}));
    // Nothing to find is an error naming the argument.
    try {
        expandFrameArguments({d + "none_%04d.vdb"});
        ADD_FAILURE() << "no error";
    } catch (const sph::surfacing::SettingsError& e) {
        EXPECT_EQ(std::string(e.what()), d + "none_%04d.vdb: no file matches the pattern");
    }
    fs::create_directories(dir / "empty");
    EXPECT_THROW(expandFrameArguments({d + "empty"}), sph::surfacing::SettingsError);
    fs::remove_all(dir);
}
