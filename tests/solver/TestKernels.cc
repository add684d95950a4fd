// Tests of the smoothing kernels (solver/Kernels.h): normalisation by quadrature over the
// ball, gradients and the viscosity Laplacian against finite differences of the closed-form
// kernels (in double), compact support, and the Akinci 2013 cohesion and adhesion splines.

#include "solver/Kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace sph;

namespace {

constexpr double kPiD = 3.14159265358979323846;

/// The support radii every test runs with (a typical one and two extremes).
const float kRadii[] = {0.01f, 0.04f, 0.5f};

/// 4 pi int_0^h r^2 W(r) dr by the midpoint rule over `shells` spherical shells.
double integrateBall(const std::function<double(double)>& w, double h, int shells = 20000) {
    double sum = 0.0;
    const double dr = h / shells;
    for (int s = 0; s < shells; ++s) {
        const double r = (s + 0.5) * dr;
        sum += 4.0 * kPiD * r * r * w(r) * dr;
    }
    return sum;
}

/// Mueller et al. 2003 viscosity kernel, in double.
double viscosityKernel(double r, double h) {
    return 15.0 / (2.0 * kPiD * h * h * h) *
           (-r * r * r / (2.0 * h * h * h) + r * r / (h * h) + h / (2.0 * r) - 1.0);
}

/// Radial Laplacian (1 / r^2) d/dr (r^2 dW/dr) by central differences of step e.
double radialLaplacian(const std::function<double(double)>& w, double r, double e) {
    const double rp = r + 0.5 * e, rm = r - 0.5 * e;
    const double dp = (w(r + e) - w(r)) / e, dm = (w(r) - w(r - e)) / e;
    return (rp * rp * dp - rm * rm * dm) / (e * r * r);
}

/// The closed-form cohesion spline of the seed's eq. (17), in double.
double cohesionReference(double r, double h) {
    const double c = 32.0 / (kPiD * std::pow(h, 9.0));
    if (r <= 0.0 || r > h) return 0.0;
    const double a = std::pow(h - r, 3.0) * std::pow(r, 3.0);
    if (2.0 * r > h) return c * a;
    return c * (2.0 * a - std::pow(h, 6.0) / 64.0);
}

} // namespace

TEST(Kernels, Poly6AndSpikyIntegrateToOne) {
    for (float h : kRadii) {
        const Kernels k(h);
        const double poly6 = integrateBall([&](double r) { return k.poly6(float(r * r)); }, h);
        const double spiky = integrateBall([&](double r) { return k.spiky(float(r)); }, h);
        EXPECT_NEAR(poly6, 1.0, 1e-3) << "h = " << h;
        EXPECT_NEAR(spiky, 1.0, 1e-3) << "h = " << h;
    }
}

TEST(Kernels, ClosedFormValues) {
    // W_poly6(0) = 315 / (64 pi h^3), W_spiky(0) = 15 / (pi h^3), relative 1e-5 (float).
    for (float h : kRadii) {
        const Kernels k(h);
        const double h3 = double(h) * h * h;
        EXPECT_NEAR(k.poly6(0.0f) * h3, 315.0 / (64.0 * kPiD), 1e-5 * 315.0 / (64.0 * kPiD));
        EXPECT_NEAR(k.spiky(0.0f) * h3, 15.0 / kPiD, 1e-5 * 15.0 / kPiD);
        EXPECT_FLOAT_EQ(k.h(), h);
        EXPECT_FLOAT_EQ(k.h2(), h * h);
    }
}

TEST(Kernels, GradientFactorsMatchFiniteDifferences) {
    // gradFactor(r) * r = dW/dr; central differences in double of step 1e-4 h on the
    // kernels evaluated in double from the float kernel's own normalisation.
    for (float h : kRadii) {
        const Kernels k(h);
        const double hd = h;
        const double poly6C = k.poly6(0.0f) / std::pow(hd, 6.0);   // W = C (h^2 - r^2)^3
        const double spikyC = k.spiky(0.0f) / std::pow(hd, 3.0);   // W = C (h - r)^3
        auto poly6 = [&](double r) { return poly6C * std::pow(hd * hd - r * r, 3.0); };
        auto spiky = [&](double r) { return spikyC * std::pow(hd - r, 3.0); };
        const double e = 1e-4 * hd;
        for (double q : {0.05, 0.2, 0.37, 0.5, 0.71, 0.9, 0.98}) {
            const double r = q * hd;
            const double dPoly6 = (poly6(r + e) - poly6(r - e)) / (2 * e);
            const double dSpiky = (spiky(r + e) - spiky(r - e)) / (2 * e);
            const double scale = std::abs(k.poly6GradFactor(0.0f)) * hd; // |dW/dr| scale
            EXPECT_NEAR(k.poly6GradFactor(float(r * r)) * r, dPoly6, 1e-4 * scale)
                << "h = " << h << ", r/h = " << q;
            const double spikyScale = 3.0 * spikyC * hd * hd;
            EXPECT_NEAR(k.spikyGradFactor(float(r)) * r, dSpiky, 1e-4 * spikyScale)
                << "h = " << h << ", r/h = " << q;
            // Gradients point inward (W decreases with r).
            EXPECT_LT(k.poly6GradFactor(float(r * r)), 0.0f);
            EXPECT_LT(k.spikyGradFactor(float(r)), 0.0f);
        }
        // And the float kernels agree with the double ones.
        for (double q : {0.1, 0.5, 0.9}) {
            const double r = q * hd;
            EXPECT_NEAR(k.poly6(float(r * r)), poly6(r), 1e-5 * poly6(0.0));
            EXPECT_NEAR(k.spiky(float(r)), spiky(r), 1e-5 * spiky(0.0));
        }
    }
}

TEST(Kernels, ViscosityLaplacianMatchesMuellerKernel) {
    // lap W_visc = 45 / (pi h^6) (h - r), checked against finite differences of W_visc itself.
    for (float h : kRadii) {
        const Kernels k(h);
        const double hd = h;
        auto w = [&](double r) { return viscosityKernel(r, hd); };
        const double scale = 45.0 / (kPiD * std::pow(hd, 5.0)); // the Laplacian at r = 0
        for (double q : {0.1, 0.25, 0.4, 0.5, 0.66, 0.8, 0.95}) {
            const double r = q * hd;
            const double fd = radialLaplacian(w, r, 1e-4 * hd);
            EXPECT_NEAR(k.viscosityLaplacian(float(r)), fd, 1e-4 * scale)
                << "h = " << h << ", r/h = " << q;
        }
        // The kernel itself is normalised (a check of the reference formula).
        EXPECT_NEAR(integrateBall(w, hd, 200000), 1.0, 1e-3) << "h = " << h;
    }
}

TEST(Kernels, VanishAtAndBeyondSupport) {
    for (float h : kRadii) {
        const Kernels k(h);
        for (float r : {h, std::nextafter(h, 2.0f * h), 1.5f * h, 10.0f * h}) {
            EXPECT_EQ(k.poly6(r * r), 0.0f) << r;
            EXPECT_EQ(k.poly6GradFactor(r * r), 0.0f) << r;
            EXPECT_EQ(k.spiky(r), 0.0f) << r;
            EXPECT_EQ(k.spikyGradFactor(r), 0.0f) << r;
            EXPECT_EQ(k.viscosityLaplacian(r), 0.0f) << r;
            EXPECT_EQ(k.adhesion(r), 0.0f) << r;
            // The cohesion spline is continuous to 0 at h.
            EXPECT_NEAR(k.cohesion(r), 0.0f, 1e-6f * std::abs(k.cohesion(0.25f * h))) << r;
        }
        EXPECT_EQ(k.poly6(h * h), 0.0f);
        EXPECT_EQ(k.spiky(h), 0.0f);
        // Just inside, everything is still positive (or negative for gradients).
        const float in = 0.999f * h;
        EXPECT_GT(k.poly6(in * in), 0.0f);
        EXPECT_GT(k.spiky(in), 0.0f);
        EXPECT_GT(k.viscosityLaplacian(in), 0.0f);
        // No direction at r = 0: the spiky gradient factor is defined as 0 there.
        EXPECT_EQ(k.spikyGradFactor(0.0f), 0.0f);
    }
}

TEST(Kernels, CohesionSpline) {
    for (float h : kRadii) {
        const Kernels k(h);
        const double peak = cohesionReference(0.75 * h, h);
        // Matches eq. (17) on both branches.
        for (double q : {0.05, 0.1, 0.2, 0.3, 0.45, 0.55, 0.7, 0.75, 0.9, 0.99}) {
            EXPECT_NEAR(k.cohesion(float(q * h)), cohesionReference(q * h, h), 1e-5 * peak)
                << "h = " << h << ", r/h = " << q;
        }
        // Continuous at h/2: both branches give h^6 / 64 times the constant there.
        const float half = 0.5f * h;
        const float below = std::nextafter(half, 0.0f), above = std::nextafter(half, h);
        const double atHalf = 32.0 / (kPiD * std::pow(double(h), 9.0)) * std::pow(double(h), 6.0) / 64.0;
        EXPECT_NEAR(k.cohesion(half), atHalf, 1e-5 * atHalf);
        EXPECT_NEAR(k.cohesion(below), atHalf, 1e-4 * atHalf);
        EXPECT_NEAR(k.cohesion(above), atHalf, 1e-4 * atHalf);
        // Repulsive (negative) for small r, attractive (positive) near h, zero at h.
        for (double q : {0.01, 0.05, 0.1, 0.2}) EXPECT_LT(k.cohesion(float(q * h)), 0.0f) << q;
        for (double q : {0.5, 0.6, 0.8, 0.95}) EXPECT_GT(k.cohesion(float(q * h)), 0.0f) << q;
        EXPECT_EQ(k.cohesion(h), 0.0f);
        EXPECT_EQ(k.cohesion(0.0f), 0.0f);
    }
}

TEST(Kernels, AdhesionSpline) {
    for (float h : kRadii) {
        const Kernels k(h);
        const double c = 0.007 / std::pow(double(h), 3.25);
        // Zero for r <= h/2 and beyond h.
        for (double q : {0.0, 0.1, 0.3, 0.49, 0.5, 1.2, 3.0})
            EXPECT_EQ(k.adhesion(float(q * h)), 0.0f) << "h = " << h << ", r/h = " << q;
        // Positive in between, matching 0.007 / h^3.25 (-4 r^2 / h + 6 r - 2 h)^(1/4).
        for (double q : {0.55, 0.6, 0.75, 0.9, 0.97}) {
            const double r = q * h;
            const double ref = c * std::pow(-4.0 * r * r / h + 6.0 * r - 2.0 * h, 0.25);
            EXPECT_GT(k.adhesion(float(r)), 0.0f);
            EXPECT_NEAR(k.adhesion(float(r)), ref, 1e-4 * ref) << "h = " << h << ", r/h = " << q;
        }
        // Largest at 3h/4, where the quartic argument peaks at h/4.
        EXPECT_NEAR(k.adhesion(0.75f * h), c * std::pow(0.25 * h, 0.25),
                    1e-5 * c * std::pow(0.25 * h, 0.25));
        EXPECT_GT(k.adhesion(0.75f * h), k.adhesion(0.6f * h));
        EXPECT_GT(k.adhesion(0.75f * h), k.adhesion(0.9f * h));
    }
}

// One typed test over every `kernel.type`: what density() and gradFactor() are for each.
namespace {

template <KernelType T> struct KernelCase {
    static constexpr KernelType type = T;
};

template <typename C> class EveryKernel : public ::testing::Test {};
using KernelCases = ::testing::Types<KernelCase<KernelType::Mueller2003>,
                                     KernelCase<KernelType::CubicSpline>,
                                     KernelCase<KernelType::WendlandC2>>;
TYPED_TEST_SUITE(EveryKernel, KernelCases);

} // namespace

TYPED_TEST(EveryKernel, DensityKernelIsNormalised) {
    for (float h : kRadii) {
        const Kernels k(h, TypeParam::type);
        EXPECT_EQ(k.type(), TypeParam::type);
        const double total =
            integrateBall([&](double r) { return k.density(float(r * r)); }, h);
        EXPECT_NEAR(total, 1.0, 1e-3) << "h = " << h;
        // Positive inside, largest at the centre.
        for (double q : {0.1, 0.4, 0.6, 0.95}) {
            const float r = float(q * h);
            EXPECT_GT(k.density(r * r), 0.0f) << q;
            EXPECT_LT(k.density(r * r), k.density(0.0f)) << q;
        }
    }
}

TYPED_TEST(EveryKernel, GradientMatchesFiniteDifferencesOfTheGradientKernel) {
    // r gradFactor(r) = dW/dr of the kernel the gradient belongs to (spiky for mueller2003,
    // which pairs poly6 densities with spiky gradients; the density kernel otherwise),
    // against central differences in double of the float kernel, step 1e-3 h, away from the
    // cubic spline's kink at h/2.
    for (float h : kRadii) {
        const Kernels k(h, TypeParam::type);
        const double hd = h;
        auto w = [&](double r) {
            return TypeParam::type == KernelType::Mueller2003 ? double(k.spiky(float(r)))
                                                              : double(k.density(float(r * r)));
        };
        const double e = 1e-3 * hd;
        const double scale = std::abs(w(0.0) / hd); // |dW/dr| ~ W(0) / h
        for (double q : {0.05, 0.2, 0.37, 0.45, 0.55, 0.71, 0.9, 0.98}) {
            const double r = q * hd;
            const double fd = (w(r + e) - w(r - e)) / (2 * e);
            EXPECT_NEAR(k.gradFactor(float(r)) * r, fd, 2e-3 * scale)
                << "h = " << h << ", r/h = " << q;
            EXPECT_LT(k.gradFactor(float(r)), 0.0f) << q;
        }
    }
}

TYPED_TEST(EveryKernel, CompactSupport) {
    for (float h : kRadii) {
        const Kernels k(h, TypeParam::type);
        for (float r : {h, std::nextafter(h, 2.0f * h), 1.5f * h, 10.0f * h}) {
            EXPECT_EQ(k.density(r * r), 0.0f) << r;
            EXPECT_EQ(k.gradFactor(r), 0.0f) << r;
        }
        const float in = 0.999f * h;
        EXPECT_GT(k.density(in * in), 0.0f);
        EXPECT_LT(k.gradFactor(in), 0.0f);
        // Finite at r = 0 (0 for spiky, which has no direction there).
        EXPECT_TRUE(std::isfinite(k.gradFactor(0.0f)));
    }
}

TEST(Kernels, SplineAndWendlandClosedForms) {
    // W(0): 8 / (pi h^3) for the cubic spline, 21 / (2 pi h^3) for Wendland C2; the cubic
    // spline at h/2: 2 / (pi h^3) from both branches.
    for (float h : kRadii) {
        const double h3 = double(h) * h * h;
        const Kernels cubic(h, KernelType::CubicSpline), wendland(h, KernelType::WendlandC2);
        EXPECT_NEAR(cubic.density(0.0f) * h3, 8.0 / kPiD, 1e-5 * 8.0 / kPiD);
        EXPECT_NEAR(wendland.density(0.0f) * h3, 21.0 / (2.0 * kPiD), 1e-5 * 21.0 / (2.0 * kPiD));
        const float half = 0.5f * h;
        EXPECT_NEAR(cubic.cubic(half) * h3, 2.0 / kPiD, 1e-5);
        EXPECT_NEAR(cubic.cubic(std::nextafter(half, h)) * h3, 2.0 / kPiD, 1e-4);
        // The default pair is the seed's.
        const Kernels seed(h);
        EXPECT_EQ(seed.type(), KernelType::Mueller2003);
        EXPECT_EQ(seed.density(0.25f * h * h), seed.poly6(0.25f * h * h));
        EXPECT_EQ(seed.gradFactor(0.5f * h), seed.spikyGradFactor(0.5f * h));
    }
}
