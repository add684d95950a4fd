#include "TestMeshes.h"

#include <render/Errors.h>
#include <render/Obstacles.h>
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

// --obstacles: sph_sim's obstacle meshes beside the frames, matched to the fluid by number.

TEST(Obstacles, ObstacleMeshNamesAreSphSimsOnly) {
    EXPECT_TRUE(isObstacleMeshName("dam_obstacles.ply"));
    EXPECT_TRUE(isObstacleMeshName("frames/dam_obstacles_0007.ply"));
    EXPECT_TRUE(isObstacleMeshName("wave_tank_obstacles_0120.PLY"));
    EXPECT_TRUE(isObstacleMeshName("glass_obstacles.obj"));
    EXPECT_FALSE(isObstacleMeshName("dam_0007.ply"));
    EXPECT_FALSE(isObstacleMeshName("dam_obstacles_0007.vdb"));
    EXPECT_FALSE(isObstacleMeshName("dam_obstacles0007.ply"));
    EXPECT_FALSE(isObstacleMeshName("_obstacles.ply"));
    EXPECT_FALSE(isObstacleMeshName("obstacles_0001.ply"));
    EXPECT_FALSE(isObstacleMeshName("dam_obstacles_0007_final.ply"));
}

TEST(Obstacles, AFoldersFluidMeshesLeaveTheObstacleMeshesOut) {
    const std::string folder = test::makeTempFolder("withobstacles");
    for (const char* name : {"dam_0001.ply", "dam_0002.ply", "dam_obstacles_0001.ply",
                             "dam_obstacles_0002.ply", "dam_obstacles.ply"}) {
        touch(fs::path(folder) / name);
    }
    const std::vector<FrameFile> frames = listSequence(folder);
    ASSERT_EQ(2u, frames.size());
    EXPECT_EQ("dam_0001", frames[0].stem);
    EXPECT_EQ("dam_0002", frames[1].stem);

    const std::string only = test::makeTempFolder("onlyobstacles");
    touch(fs::path(only) / "dam_obstacles.ply");
    touch(fs::path(only) / "dam_0001.vdb");
    EXPECT_EQ(only + ": no meshes (.ply, .obj, .stl, .off) in the folder but obstacle meshes "
                     "(<stem>_obstacles*.ply: give them with --obstacles)",
              errorOf(only));
    fs::remove_all(folder);
    fs::remove_all(only);
}

namespace {

std::string obstacleErrorOf(const std::vector<std::string>& paths) {
    try {
        ObstacleFiles::resolve(paths);
    } catch (const SequenceError& e) {
        return e.what();
    }
    return "no error";
}

std::string pathErrorOf(const ObstacleFiles& files, const std::string& frame) {
    try {
        return "no error: " + files.pathFor(frameFileOf(frame));
    } catch (const RenderError& e) {
        return e.what();
    }
}

} // namespace

TEST(Obstacles, AFoldersNumberedMeshesAreMatchedByFrameNumber) {
    const std::string folder = test::makeTempFolder("numbered");
    for (const char* name : {"dam_obstacles_0001.ply", "dam_obstacles_0002.ply",
                             "dam_obstacles_0003.ply", "dam_0001.vdb", "notes.txt"}) {
        touch(fs::path(folder) / name);
    }
    const ObstacleFiles files = ObstacleFiles::resolve({folder});
    EXPECT_FALSE(files.empty());
    EXPECT_EQ(folder + "/dam_obstacles_0002.ply", files.pathFor(frameFileOf("m/dam_0002.ply")));
    EXPECT_EQ(folder + "/dam_obstacles_0003.ply", files.pathFor(frameFileOf("m/dam_3.obj")));
    EXPECT_EQ(folder + "/dam_obstacles_0001.ply", files.pathFor(frameFileOf("f/dam_0001.vdb")));
    // One scene in the folder: the number alone decides, whatever the fluid meshes are called.
    EXPECT_EQ(folder + "/dam_obstacles_0001.ply", files.pathFor(frameFileOf("m/blob_0001.ply")));
    try {
        files.pathFor(frameFileOf("meshes/dam_0004.ply"));
        FAIL() << "frame 4 has no obstacle mesh";
    } catch (const MeshError& e) {
        EXPECT_EQ(folder + "/dam_obstacles_0004.ply", e.file());
        EXPECT_EQ(folder + "/dam_obstacles_0004.ply: no such obstacle mesh (for frame 4, "
                           "meshes/dam_0004.ply)",
                  std::string(e.what()));
    }
    EXPECT_EQ("meshes/still.ply: no frame number in the name to find its obstacle mesh by (" +
                  folder + "/dam_obstacles_0001.ply ...)",
              pathErrorOf(files, "meshes/still.ply"));
    fs::remove_all(folder);
}

TEST(Obstacles, OneMeshForEveryFrameAListOfFilesAndSeveralScenes) {
    const std::string folder = test::makeTempFolder("scenes");
    for (const char* name : {"dam_obstacles_0001.ply", "dam_obstacles_0002.ply",
                             "wave_obstacles_0001.ply", "glass_obstacles.ply", "box.obj"}) {
        touch(fs::path(folder) / name);
    }
    // One file: every frame, numbered or not.
    const ObstacleFiles single = ObstacleFiles::resolve({folder + "/box.obj"});
    EXPECT_EQ(folder + "/box.obj", single.pathFor(frameFileOf("m/dam_0009.ply")));
    EXPECT_EQ(folder + "/box.obj", single.pathFor(frameFileOf("m/still.ply")));

    // A folder of several scenes: each frame gets its own scene's.
    const ObstacleFiles scenes = ObstacleFiles::resolve({folder});
    EXPECT_EQ(folder + "/dam_obstacles_0002.ply", scenes.pathFor(frameFileOf("m/dam_0002.ply")));
    EXPECT_EQ(folder + "/wave_obstacles_0001.ply", scenes.pathFor(frameFileOf("m/wave_0001.ply")));
    EXPECT_EQ(folder + "/glass_obstacles.ply", scenes.pathFor(frameFileOf("m/glass_0040.ply")));
    EXPECT_EQ(folder + "/wave_obstacles_0002.ply: no such obstacle mesh (for frame 2, "
                       "m/wave_0002.ply)",
              pathErrorOf(scenes, "m/wave_0002.ply"));
    EXPECT_EQ(folder + "/blob_obstacles_0002.ply: no such obstacle mesh (for frame 2, "
                       "m/blob_0002.ply)",
              pathErrorOf(scenes, "m/blob_0002.ply"));

    // A list of files, in any order: by number.
    const ObstacleFiles list = ObstacleFiles::resolve(
        {folder + "/dam_obstacles_0002.ply", folder + "/dam_obstacles_0001.ply"});
    EXPECT_EQ(folder + "/dam_obstacles_0001.ply", list.pathFor(frameFileOf("m/dam_0001.ply")));
    EXPECT_EQ(folder + "/dam_obstacles_0002.ply", list.pathFor(frameFileOf("m/dam_0002.ply")));
    EXPECT_EQ(folder + "/dam_obstacles_0003.ply: no such obstacle mesh (for frame 3, "
                       "m/dam_0003.ply)",
              pathErrorOf(list, "m/dam_0003.ply"));

    // A folder with only the still obstacles: every frame.
    const std::string still = test::makeTempFolder("still");
    touch(fs::path(still) / "glass_obstacles.ply");
    const ObstacleFiles stillFiles = ObstacleFiles::resolve({still});
    EXPECT_EQ(still + "/glass_obstacles.ply", stillFiles.pathFor(frameFileOf("m/glass_0003.ply")));
    EXPECT_EQ(still + "/glass_obstacles.ply", stillFiles.pathFor(frameFileOf("m/other.ply")));
    EXPECT_TRUE(ObstacleFiles().empty());
    fs::remove_all(folder);
    fs::remove_all(still);
}

TEST(Obstacles, BadObstaclePathsAreRejectedWithTheirName) {
    const std::string root = test::makeTempFolder("badobstacles");
    EXPECT_EQ(root + "/none: no such obstacle mesh or folder", obstacleErrorOf({root + "/none"}));
    touch(root + "/notes.txt");
    EXPECT_EQ(root + "/notes.txt: not a mesh file (.ply, .obj, .stl, .off)",
              obstacleErrorOf({root + "/notes.txt"}));
    touch(root + "/dam_0001.ply"); // a fluid mesh is no obstacle mesh of a folder
    EXPECT_EQ(root + ": no obstacle meshes (<stem>_obstacles.ply or <stem>_obstacles_NNNN.ply) in "
                     "the folder",
              obstacleErrorOf({root}));
    touch(root + "/dam_obstacles_0001.ply");
    touch(root + "/dam_obstacles_1.ply");
    touch(root + "/dam_obstacles.ply");
    EXPECT_EQ(root + "/none.ply: no such obstacle mesh",
              obstacleErrorOf({root + "/dam_obstacles_0001.ply", root + "/none.ply"}));
    EXPECT_EQ(root + "/dam_obstacles.ply: no frame number in the name (a list of obstacle meshes "
                     "has one a frame, e.g. dam_obstacles_0007.ply)",
              obstacleErrorOf({root + "/dam_obstacles_0001.ply", root + "/dam_obstacles.ply"}));
    EXPECT_EQ(root + "/dam_obstacles_1.ply: a second obstacle mesh for frame 1 (" + root +
                  "/dam_obstacles_0001.ply)",
              obstacleErrorOf({root + "/dam_obstacles_0001.ply", root + "/dam_obstacles_1.ply"}));
    EXPECT_EQ(root + ": not a file (give one folder, or files)",
              obstacleErrorOf({root + "/dam_obstacles_0001.ply", root}));
    fs::remove_all(root);
}
