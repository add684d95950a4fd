#include "Renderer.h"

#include "Errors.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace sph {
namespace render {

struct Renderer::Buffers {
    GLuint vao = 0;
    GLuint vbo = 0;
    GLuint ebo = 0;
    GLsizei indexCount = 0;

    Buffers() {
        glGenVertexArrays(1, &vao);
        glGenBuffers(1, &vbo);
        glGenBuffers(1, &ebo);
    }
    ~Buffers() {
        glDeleteBuffers(1, &ebo);
        glDeleteBuffers(1, &vbo);
        glDeleteVertexArrays(1, &vao);
    }
    Buffers(const Buffers&) = delete;
    Buffers& operator=(const Buffers&) = delete;

    /// Positions first, then normals, in one buffer.
    void upload(const std::vector<float>& positions, const std::vector<float>& normals,
                const std::vector<uint32_t>& indices) {
        const GLsizeiptr posBytes = GLsizeiptr(positions.size() * sizeof(float));
        const GLsizeiptr nrmBytes = GLsizeiptr(normals.size() * sizeof(float));
        glBindVertexArray(vao);
        glBindBuffer(GL_ARRAY_BUFFER, vbo);
        glBufferData(GL_ARRAY_BUFFER, posBytes + nrmBytes, nullptr, GL_STATIC_DRAW);
        if (posBytes > 0)
            glBufferSubData(GL_ARRAY_BUFFER, 0, posBytes, positions.data());
        if (nrmBytes > 0)
            glBufferSubData(GL_ARRAY_BUFFER, posBytes, nrmBytes, normals.data());
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0,
                              reinterpret_cast<const void*>(static_cast<uintptr_t>(posBytes)));
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(uint32_t)),
                     indices.empty() ? nullptr : indices.data(), GL_STATIC_DRAW);
        glBindVertexArray(0);
        indexCount = GLsizei(indices.size());
    }
};

void checkGl(const char* where) {
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) {
        char code[16];
        std::snprintf(code, sizeof(code), "0x%04x", unsigned(error));
        throw GlError(std::string("OpenGL: ") + where + ": error " + code);
    }
}

Eigen::Vector3f defaultLightDirection(const Camera& camera) {
    const Eigen::Matrix4f v = camera.view();
    const Eigen::Vector3f right = v.block<1, 3>(0, 0).transpose();
    const Eigen::Vector3f back = v.block<1, 3>(2, 0).transpose();
    return (-0.25f * right + 1.0f * Eigen::Vector3f::UnitY() + 0.7f * back).normalized();
}

Renderer::Renderer()
    : mProgram(std::make_unique<ShaderProgram>(kSurfaceVertexShader, kSurfaceFragmentShader)),
      mMesh(std::make_unique<Buffers>()), mObstacles(std::make_unique<Buffers>()),
      mFloor(std::make_unique<Buffers>()), mContainer(std::make_unique<Buffers>()),
      mPointProgram(std::make_unique<ShaderProgram>(kPointVertexShader, kPointFragmentShader)) {
    glGenVertexArrays(1, &mPointVao);
    glGenBuffers(1, &mPointVbo);
    checkGl("creating the renderer");
}

Renderer::~Renderer() {
    glDeleteBuffers(1, &mPointVbo);
    glDeleteVertexArrays(1, &mPointVao);
}

void Renderer::setWhitewater(const std::vector<float>& positions,
                             const std::vector<uint8_t>& kinds, float radius) {
    const size_t n = positions.size() / 3;
    if (kinds.size() != n)
        throw GlError("whitewater: one kind a particle is needed");
    // Interleaved x, y, z, kind as floats.
    std::vector<float> data(4 * n);
    for (size_t i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a)
            data[4 * i + size_t(a)] = positions[3 * i + size_t(a)];
        data[4 * i + 3] = float(kinds[i]);
    }
    glBindVertexArray(mPointVao);
    glBindBuffer(GL_ARRAY_BUFFER, mPointVbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)),
                 data.empty() ? nullptr : data.data(), GL_DYNAMIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 4 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    glBindVertexArray(0);
    mPointCount = GLsizei(n);
    mPointRadius = radius;
    checkGl("uploading the whitewater");
}

void Renderer::setMesh(const Mesh& mesh) {
    mMesh->upload(mesh.positions, mesh.normals, mesh.indices);
    checkGl("uploading a mesh");
}

void Renderer::setObstacles(const Mesh& obstacles) {
    mObstacles->upload(obstacles.positions, obstacles.normals, obstacles.indices);
    checkGl("uploading the obstacles");
}

void Renderer::setFloor(const Bounds& sceneBounds) {
    if (sceneBounds.empty()) {
        mHasFloor = false;
        return;
    }
    const Eigen::Vector3f c = sceneBounds.center();
    const Eigen::Vector3f size = sceneBounds.max - sceneBounds.min;
    const float half = 2.5f * std::max({size.x(), size.z(), sceneBounds.radius(), 1e-3f});
    // A hair below the lowest point, so that fluid resting on the floor does not z-fight it.
    const float y = sceneBounds.min.y() - 2e-3f * std::max(sceneBounds.radius(), 1e-3f);
    const std::vector<float> positions = {
        c.x() - half, y, c.z() - half, c.x() + half, y, c.z() - half,
        c.x() + half, y, c.z() + half, c.x() - half, y, c.z() + half};
    const std::vector<float> normals = {0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
    const std::vector<uint32_t> indices = {0, 2, 1, 0, 3, 2};
    mFloor->upload(positions, normals, indices);
    // Squares of a "round" size: a power of ten, or 2 or 5 times one, about 1/5 of the scene.
    const float raw = std::max({size.x(), size.z(), sceneBounds.radius()}) / 5.0f;
    const float decade = std::pow(10.0f, std::floor(std::log10(std::max(raw, 1e-6f))));
    const float ratio = raw / decade;
    mFloorCell = decade * (ratio < 1.5f ? 1.0f : ratio < 3.5f ? 2.0f : ratio < 7.5f ? 5.0f : 10.0f);
    mHasFloor = true;
    checkGl("uploading the floor");
}

void Renderer::setContainer(const Bounds& box, float halfWidth) {
    std::vector<float> positions, normals;
    std::vector<uint32_t> indices;
    if (!box.empty()) {
        const float t = halfWidth;
        // One beam: a box from lo to hi, 6 faces of 4 vertices with their own normals.
        auto beam = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
            for (int axis = 0; axis < 3; ++axis)
                for (int side = 0; side < 2; ++side) {
                    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
                    const uint32_t base = uint32_t(positions.size() / 3);
                    for (int corner = 0; corner < 4; ++corner) {
                        Eigen::Vector3f p;
                        p[axis] = side ? hi[axis] : lo[axis];
                        p[u] = (corner == 1 || corner == 2) ? hi[u] : lo[u];
                        p[v] = (corner >= 2) ? hi[v] : lo[v];
                        positions.insert(positions.end(), {p.x(), p.y(), p.z()});
                        Eigen::Vector3f n = Eigen::Vector3f::Zero();
                        n[axis] = side ? 1.0f : -1.0f;
                        normals.insert(normals.end(), {n.x(), n.y(), n.z()});
                    }
                    indices.insert(indices.end(),
                                   {base, base + 1, base + 2, base, base + 2, base + 3});
                }
        };
        const Eigen::Vector3f c[2] = {box.min, box.max};
        for (int axis = 0; axis < 3; ++axis) {
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b) {
                    Eigen::Vector3f lo, hi;
                    lo[axis] = box.min[axis] - t;
                    hi[axis] = box.max[axis] + t;
                    lo[u] = c[a][u] - t;
                    hi[u] = c[a][u] + t;
                    lo[v] = c[b][v] - t;
                    hi[v] = c[b][v] + t;
                    beam(lo, hi);
                }
        }
    }
    mContainer->upload(positions, normals, indices);
    checkGl("uploading the container");
}

void Renderer::drawBuffers(const Buffers& buffers) const {
    if (buffers.indexCount == 0)
        return;
    glBindVertexArray(buffers.vao);
    glDrawElements(GL_TRIANGLES, buffers.indexCount, GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
}

void Renderer::draw(const Camera& camera, int width, int height, const RenderSettings& settings) {
    glViewport(0, 0, width, height);
    glClearColor(settings.background.x(), settings.background.y(), settings.background.z(), 1.0f);
    glClearDepth(1.0);
    glDepthMask(GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);

    const Eigen::Matrix4f viewProjection =
        camera.projection(float(width) / float(std::max(height, 1))) * camera.view();
    const Eigen::Vector3f eye = camera.eye();
    const Eigen::Vector3f light = settings.lightDirection ? settings.lightDirection->normalized()
                                                          : defaultLightDirection(camera);

    mProgram->use();
    glUniformMatrix4fv(mProgram->uniform("uViewProjection"), 1, GL_FALSE, viewProjection.data());
    glUniform3fv(mProgram->uniform("uEye"), 1, eye.data());
    glUniform3fv(mProgram->uniform("uLightDirection"), 1, light.data());
    glUniform3fv(mProgram->uniform("uLightColor"), 1, settings.lightColor.data());
    glUniform1f(mProgram->uniform("uCell"), mFloorCell);

    if (settings.floor && mHasFloor) {
        glUniform3fv(mProgram->uniform("uColor"), 1, settings.floorColor.data());
        glUniform1f(mProgram->uniform("uAlpha"), 1.0f);
        glUniform1i(mProgram->uniform("uChecker"), 1);
        drawBuffers(*mFloor);
    }

    glUniform1i(mProgram->uniform("uChecker"), 0);
    glUniform1i(mProgram->uniform("uWater"), 0);
    if (settings.wireframe)
        glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    // The container's outline and the obstacles first, opaque, so that see-through water
    // blends over them.
    glUniform3fv(mProgram->uniform("uColor"), 1, settings.containerColor.data());
    glUniform1f(mProgram->uniform("uAlpha"), 1.0f);
    drawBuffers(*mContainer);
    glUniform3fv(mProgram->uniform("uColor"), 1, settings.obstacleColor.data());
    glUniform1f(mProgram->uniform("uAlpha"), 1.0f);
    drawBuffers(*mObstacles);

    if (mPointCount > 0 && mPointRadius > 0.0f) {
        // Whitewater, opaque, before the (maybe see-through) water.
        mPointProgram->use();
        glEnable(GL_PROGRAM_POINT_SIZE);
        glUniformMatrix4fv(mPointProgram->uniform("uViewProjection"), 1, GL_FALSE,
                           viewProjection.data());
        glUniform1f(mPointProgram->uniform("uRadius"), mPointRadius);
        const float fovY = camera.fovY * 3.14159265f / 180.0f;
        glUniform1f(mPointProgram->uniform("uPixelScale"),
                    float(height) / (2.0f * std::tan(0.5f * fovY)));
        const Eigen::Vector3f lightView = (camera.view().block<3, 3>(0, 0) * light).normalized();
        glUniform3fv(mPointProgram->uniform("uLightView"), 1, lightView.data());
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        glBindVertexArray(mPointVao);
        glDrawArrays(GL_POINTS, 0, mPointCount);
        glBindVertexArray(0);
        glDisable(GL_PROGRAM_POINT_SIZE);
        mProgram->use();
        if (settings.wireframe)
            glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    }

    glUniform3fv(mProgram->uniform("uColor"), 1, settings.color.data());
    glUniform1f(mProgram->uniform("uAlpha"), settings.alpha);
    glUniform1i(mProgram->uniform("uWater"), settings.water ? 1 : 0);
    if (settings.alpha < 1.0f) {
        // Without sorting: far faces first, then near ones, both blended over what is behind.
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        glDepthMask(GL_FALSE);
        glEnable(GL_CULL_FACE);
        glCullFace(GL_FRONT);
        drawBuffers(*mMesh);
        glCullFace(GL_BACK);
        drawBuffers(*mMesh);
        glDisable(GL_CULL_FACE);
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
    } else {
        drawBuffers(*mMesh);
    }
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glUseProgram(0);
    checkGl("drawing a frame");
}

} // namespace render
} // namespace sph
