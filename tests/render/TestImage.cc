#include "TestMeshes.h"

#include <render/Errors.h>
#include <render/Image.h>
#include <render/Options.h>

#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;
using namespace sph::render;

TEST(Image, PngRoundTripsAndLeavesNoTemporaryFile) {
    const std::string folder = test::makeTempFolder("png");
    Image image(5, 3);
    for (int y = 0; y < 3; ++y) {
        for (int x = 0; x < 5; ++x) {
            uint8_t* p = image.at(x, y);
            p[0] = uint8_t(50 * x);
            p[1] = uint8_t(80 * y);
            p[2] = uint8_t(x + y);
            p[3] = 255;
        }
    }
    writePng(folder + "/a.png", image);
    const Image back = readPng(folder + "/a.png");
    EXPECT_EQ(5, back.width);
    EXPECT_EQ(3, back.height);
    EXPECT_EQ(image.pixels, back.pixels);
    size_t files = 0;
    for (const auto& entry : fs::directory_iterator(folder)) {
        EXPECT_EQ("a.png", entry.path().filename().string());
        ++files;
    }
    EXPECT_EQ(1u, files);
    fs::remove_all(folder);
}

TEST(Image, UnwritablePathThrowsAndLeavesNothing) {
    const std::string folder = test::makeTempFolder("pngbad");
    EXPECT_THROW(writePng(folder + "/no/such/dir/a.png", Image(2, 2)), ImageError);
    EXPECT_THROW(writePng(folder + "/empty.png", Image()), ImageError);
    EXPECT_TRUE(fs::is_empty(folder));
    EXPECT_THROW(readPng(folder + "/missing.png"), ImageError);
    fs::remove_all(folder);
}

TEST(Options, SizesAndVectors) {
    EXPECT_EQ(std::make_pair(1280, 720), parseSize("1280x720", "--size"));
    EXPECT_EQ(std::make_pair(3, 5), parseSize("3X5", "--size"));
    for (const char* bad : {"1280", "0x10", "x10", "10x", "-5x5", "10x10x", "ax2", "99999x2"}) {
        EXPECT_THROW(parseSize(bad, "--size"), RenderError) << bad;
    }
    try {
        parseSize("12by5", "--size");
        FAIL();
    } catch (const RenderError& e) {
        EXPECT_EQ(0u, std::string(e.what()).find("--size: '12by5'")) << e.what();
    }
    EXPECT_TRUE(parseVector3("1,-2.5,3e-1", "--eye").isApprox(Eigen::Vector3f(1, -2.5f, 0.3f)));
    EXPECT_EQ(2u, parseNumbers("30,25", "--camera", 2, 3).size());
    EXPECT_THROW(parseNumbers("30", "--camera", 2, 3), RenderError);
    EXPECT_THROW(parseNumbers("1,2,3,4", "--camera", 2, 3), RenderError);
    EXPECT_THROW(parseNumbers("1,,3", "--camera", 2, 3), RenderError);
    EXPECT_THROW(parseNumbers("1,nan,3", "--camera", 2, 3), RenderError);
}
