#include "TestMeshes.h"

#include <render/Errors.h>
#include <render/Sequence.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace sph::render;

namespace {

void touch(const fs::path& path) {
    std::ofstream(path) << "x\n";
}

std::string errorOf(const std::string& folder) {
    try {
        listSequence(folder);
    } catch (const SequenceError& e) {
        return e.what();
    }
    return "no error";
}

} // namespace

TEST(Sequence, FrameNumberIsTheLastRunOfDigitsInTheStem) {
    EXPECT_EQ(7, frameNumber("dam_0007.ply"));
    EXPECT_EQ(7, frameNumber("/some/where2/dam_0007.ply"));
    EXPECT_EQ(13, frameNumber("a2b_013.obj"));
    EXPECT_EQ(120, frameNumber("frame120_final.obj"));
    EXPECT_EQ(0, frameNumber("dam_0000.ply"));
    EXPECT_EQ(-1, frameNumber("mesh.ply"));
}

TEST(Sequence, OrdersByFrameNumberNotByName) {
    const std::string folder = test::makeTempFolder("order");
    for (const char* name :
         {"dam_10.ply", "dam_2.ply", "dam_0001.ply", "notes.txt", "dam_3.OBJ", "still.ply"}) {
        touch(fs::path(folder) / name);
    }
    fs::create_directory(fs::path(folder) / "dam_0.ply"); // a folder, not a mesh
    const std::vector<FrameFile> frames = listSequence(folder);
    ASSERT_EQ(5u, frames.size());
    EXPECT_EQ("still", frames[0].stem);
    EXPECT_EQ(-1, frames[0].number);
    EXPECT_EQ("dam_0001", frames[1].stem);
    EXPECT_EQ("dam_2", frames[2].stem);
    EXPECT_EQ("dam_3", frames[3].stem);
    EXPECT_EQ("dam_10", frames[4].stem);
    EXPECT_EQ((fs::path(folder) / "dam_10.ply").string(), frames[4].path);
    fs::remove_all(folder);
}

TEST(Sequence, PictureIsNamedAfterTheMesh) {
    const FrameFile frame{"meshes/dam_0007.ply", "dam_0007", 7};
    EXPECT_EQ("renders/dam_0007.png", picturePath("renders", frame));
    EXPECT_EQ("renders/dam_0007.png", picturePath("renders/", frame));
}

TEST(Sequence, BadFoldersAreRejectedWithTheirName) {
    const std::string root = test::makeTempFolder("bad");
    const std::string missing = root + "/missing";
    EXPECT_EQ(missing + ": no such folder", errorOf(missing));

    const std::string file = root + "/file.ply";
    touch(file);
    EXPECT_EQ(file + ": not a folder", errorOf(file));

    const std::string empty = root + "/empty";
    fs::create_directory(empty);
    EXPECT_EQ(empty + ": no meshes (.ply, .obj, .stl, .off) in the folder", errorOf(empty));

    const std::string other = root + "/other";
    fs::create_directory(other);
    touch(other + "/readme.txt");
    touch(other + "/dam_0001.png");
    EXPECT_EQ(other + ": no meshes (.ply, .obj, .stl, .off) in the folder", errorOf(other));
    fs::remove_all(root);
}
