#pragma once
/// @file Shaders.h  The GLSL 330 core shaders shared by sph_view and sph_render, and a program
/// wrapper. Needs a current OpenGL 3.3 core context (loaded through libepoxy).

#include <epoxy/gl.h>

#include <string>

namespace sph {
namespace render {

/// Vertex shader: world position and normal to the fragment shader.
extern const char* const kSurfaceVertexShader;
/// Fragment shader: the thesis's Phong model (ambient 0.1, diffuse max(n.l, 0), specular 0.5
/// with exponent 32, all times light and object colour) with an alpha, and a checker floor.
extern const char* const kSurfaceFragmentShader;

/// Point sprites for whitewater: each point a lit disc of uRadius world units (gl_PointSize
/// from the projection, GL_PROGRAM_POINT_SIZE), white for spray and foam, pale blue for
/// bubbles (attribute 1, the kind: 0 spray, 1 foam, 2 bubble).
extern const char* const kPointVertexShader;
extern const char* const kPointFragmentShader;

/// A linked vertex + fragment program. Move-only; deletes the program with it.
class ShaderProgram {
public:
    /// Compiles and links the two stages.
    /// @throw GlError with the driver's log if a stage does not compile or link.
    ShaderProgram(const char* vertexSource, const char* fragmentSource);
    ~ShaderProgram();
    ShaderProgram(const ShaderProgram&) = delete;
    ShaderProgram& operator=(const ShaderProgram&) = delete;

    /// Binds the program.
    void use() const { glUseProgram(mId); }
    /// Location of a uniform (-1 if the compiler removed it).
    GLint uniform(const char* name) const { return glGetUniformLocation(mId, name); }
    /// The GL name of the program.
    GLuint id() const { return mId; }

private:
    GLuint mId = 0;
};

} // namespace render
} // namespace sph
