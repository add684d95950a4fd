#pragma once
/// @file Renderer.h  Draws one mesh with Phong shading over a floor, into whatever framebuffer
/// is bound. The one renderer behind both sph_view (window) and sph_render (offscreen).

#include "Camera.h"
#include "Mesh.h"
#include "Shaders.h"

#include <Eigen/Core>

#include <memory>
#include <cstdint>
#include <optional>
#include <vector>

namespace sph {
namespace render {

/// How a frame looks. Colours are linear RGB in [0, 1].
struct RenderSettings {
    Eigen::Vector3f color = Eigen::Vector3f(0.20f, 0.45f, 0.85f); ///< object colour (water)
    float alpha = 1.0f;                                           ///< 1 opaque, < 1 blended
    /// Colour of the obstacles (Renderer::setObstacles()), always opaque: a neutral grey.
    Eigen::Vector3f obstacleColor = Eigen::Vector3f::Constant(0.5f);
    /// Colour of the container's outline (Renderer::setContainer()): light, on the dark
    /// background.
    Eigen::Vector3f containerColor = Eigen::Vector3f::Constant(0.85f);
    Eigen::Vector3f lightColor = Eigen::Vector3f::Ones();
    /// Direction towards the light in world space; unset: above and to the left of the camera.
    std::optional<Eigen::Vector3f> lightDirection;
    bool floor = true; ///< checker floor under it
    Eigen::Vector3f floorColor = Eigen::Vector3f(0.75f, 0.75f, 0.72f);
    Eigen::Vector3f background = Eigen::Vector3f(0.16f, 0.18f, 0.22f);
    bool wireframe = false; ///< mesh edges only
    /// The fluid in the water look: Schlick's Fresnel reflection of a sky gradient over the
    /// body colour, a sun glint, more opaque at grazing angles (the thesis's Phong when false;
    /// the floor, obstacles and container stay Phong).
    bool water = false;
};

/// The direction towards the light used when RenderSettings::lightDirection is unset:
/// up, a little to the left of and behind the camera, so that what the camera sees is lit.
Eigen::Vector3f defaultLightDirection(const Camera& camera);

/// GPU state for drawing meshes: the shader program, the mesh, obstacle and floor buffers.
/// Needs a current OpenGL 3.3 core context for its whole life.
class Renderer {
public:
    /// Compiles the shaders. @throw GlError if they do not compile.
    Renderer();
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// Uploads @a mesh, replacing the previous one (an empty mesh draws nothing).
    void setMesh(const Mesh& mesh);
    /// Uploads the obstacles' mesh, drawn opaque in RenderSettings::obstacleColor with the same
    /// shader, replacing the previous one (an empty mesh, the default, draws none).
    void setObstacles(const Mesh& obstacles);
    /// Places the floor just under @a sceneBounds, reaching well beyond them in x and z.
    void setFloor(const Bounds& sceneBounds);
    /// The container to outline: its 12 edges as square beams @a halfWidth either side of
    /// the edge (scene units; an empty box, the default, draws none).
    void setContainer(const Bounds& box, float halfWidth);
    /// Uploads whitewater particles (3 floats each) and their kinds (0 spray, 1 foam, 2
    /// bubble), drawn as lit discs of @a radius (scene units) before the fluid, so that
    /// see-through water shows the bubbles inside it; none by default.
    void setWhitewater(const std::vector<float>& positions, const std::vector<uint8_t>& kinds,
                       float radius);
    /// Clears the bound framebuffer and draws floor, obstacles and mesh into a width x height
    /// viewport.
    /// @throw GlError if OpenGL reports an error.
    void draw(const Camera& camera, int width, int height, const RenderSettings& settings);

private:
    struct Buffers;
    void drawBuffers(const Buffers& buffers) const;

    std::unique_ptr<ShaderProgram> mProgram;
    std::unique_ptr<Buffers> mMesh;
    std::unique_ptr<Buffers> mObstacles;
    std::unique_ptr<Buffers> mFloor;
    std::unique_ptr<Buffers> mContainer;
    std::unique_ptr<ShaderProgram> mPointProgram;
    GLuint mPointVao = 0, mPointVbo = 0;
    GLsizei mPointCount = 0;
    float mPointRadius = 0.0f;
    float mFloorCell = 0.1f;
    bool mHasFloor = false;
};

/// Throws GlError naming @a where if glGetError() reports an error.
void checkGl(const char* where);

} // namespace render
} // namespace sph
