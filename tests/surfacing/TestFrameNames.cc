// Mesh names, frame numbers and --frames ranges.
#include <surfacing/Errors.h>
#include <surfacing/FrameNames.h>

#include <gtest/gtest.h>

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
