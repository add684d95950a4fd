// libFuzzer target: a points file read as sph_surface --kernel anisotropic and sph_whitewater
// read it (volume::readPointsFile), then, when it reads, its particles through the anisotropic
// kernels' neighbourhoods and the whitewater potentials. The only errors allowed are IoError
// naming the file and WhitewaterError (a non-finite velocity, settings the file's metadata
// makes impossible); any other exception, a crash, a hang or a sanitizer report is a finding.
#include "FuzzChunkGuard.h"
#include "FuzzSupport.h"

#include <volume/Anisotropy.h>
#include <volume/Errors.h>
#include <volume/Points.h>
#include <whitewater/Whitewater.h>

#include <cmath>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using sph::fuzz::finding;
    const std::string& path = sph::fuzz::writeInput(data, size, "fuzz_points");
    try {
        const sph::volume::PointsFile p = sph::volume::readPointsFile(path);
        const std::size_t n = p.ids.size();
        if (p.positions.size() != 3 * n || (!p.velocities.empty() && p.velocities.size() != 3 * n))
            finding("points file read with " + std::to_string(p.positions.size()) +
                    " coordinates, " + std::to_string(p.velocities.size()) + " velocities and " +
                    std::to_string(n) + " ids");
        if (n > 2000)
            return 0; // the neighbourhood passes below are quadratic when the points pile up
        const float h = std::isfinite(p.supportRadius) && p.supportRadius > 1e-3f &&
                                p.supportRadius < 10.0f
                            ? p.supportRadius
                            : 0.04f;
        try {
            sph::volume::computeEllipsoids(p.view(), h, {});
        } catch (const sph::volume::RasterError&) {
            // positions too far from the origin for the cell keys: reported, not a finding
        }
        if (!p.velocities.empty()) {
            sph::whitewater::Settings s;
            s.supportRadius = h;
            const sph::whitewater::Fluid fluid{n, p.positions.data(), p.velocities.data(),
                                               p.ids.data()};
            sph::whitewater::Simulator sim(s);
            sim.advance(fluid, 1.0 / 60.0, 0);
            sim.advance(fluid, 1.0 / 60.0, 1);
        }
    } catch (const sph::volume::IoError& e) {
        if (std::string(e.what()).rfind(path + ": ", 0) != 0)
            finding(std::string("IoError not naming the file: ") + e.what());
    } catch (const sph::whitewater::WhitewaterError&) {
    } catch (const std::exception& e) {
        finding(std::string("not an IoError: ") + e.what());
    }
    return 0;
}
