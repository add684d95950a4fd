#include "Shaders.h"

#include "Errors.h"

#include <algorithm>
#include <vector>

namespace sph {
namespace render {

const char* const kSurfaceVertexShader = R"glsl(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uViewProjection;
out vec3 vPosition;
out vec3 vNormal;
void main()
{
    vPosition = aPosition;
    vNormal = aNormal;
    gl_Position = uViewProjection * vec4(aPosition, 1.0);
}
)glsl";

const char* const kSurfaceFragmentShader = R"glsl(#version 330 core
in vec3 vPosition;
in vec3 vNormal;
uniform vec3 uEye;
uniform vec3 uLightDirection; // towards the light, unit length
uniform vec3 uLightColor;
uniform vec3 uColor;
uniform float uAlpha;
uniform int uChecker;         // 1 for the floor: two shades of uColor in squares of uCell
uniform float uCell;
uniform int uWater;           // 1: the water look (Fresnel reflection of a sky), else Phong
out vec4 fragColor;
// A clear sky: pale at the horizon, deeper blue overhead, a dim ground below.
vec3 sky(vec3 d)
{
    if (d.y < 0.0)
        return mix(vec3(0.42, 0.40, 0.37), vec3(0.25, 0.24, 0.22), min(-d.y * 4.0, 1.0));
    return mix(vec3(0.80, 0.86, 0.92), vec3(0.22, 0.42, 0.78), sqrt(d.y));
}
void main()
{
    vec3 color = uColor;
    if (uChecker == 1) {
        vec2 cell = floor(vPosition.xz / uCell);
        color *= (mod(cell.x + cell.y, 2.0) < 0.5) ? 1.0 : 0.8;
    }
    vec3 n = normalize(vNormal);
    vec3 l = normalize(uLightDirection);
    vec3 v = normalize(uEye - vPosition);
    // Phong, as in the thesis: ambient 0.1, diffuse max(n.l, 0), specular 0.5 * (v.r)^32.
    float ambient = 0.1;
    float diffuse = max(dot(n, l), 0.0);
    float specular = 0.0;
    if (diffuse > 0.0) {
        specular = 0.5 * pow(max(dot(v, reflect(-l, n)), 0.0), 32.0);
    }
    if (uWater == 1) {
        // Schlick's Fresnel term for water (F0 = 0.02): the sky reflected at grazing angles,
        // the body colour (lit softly) where the surface faces the camera, a sharp sun glint;
        // more opaque where more is reflected.
        if (dot(n, v) < 0.0)
            n = -n; // the far side of a see-through surface
        float f = 0.02 + 0.98 * pow(1.0 - max(dot(n, v), 0.0), 5.0);
        vec3 body = color * (0.25 + 0.55 * diffuse) * uLightColor;
        vec3 glint = vec3(1.5) * pow(max(dot(v, reflect(-l, n)), 0.0), 200.0);
        vec3 c = mix(body, sky(reflect(-v, n)), f) + glint * uLightColor;
        fragColor = vec4(min(c, vec3(1.0)), mix(uAlpha, 1.0, f));
        return;
    }
    vec3 lit = (ambient + diffuse + specular) * uLightColor * color;
    fragColor = vec4(min(lit, vec3(1.0)), uAlpha);
}
)glsl";

const char* const kPointVertexShader = R"glsl(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in float aKind;
uniform mat4 uViewProjection;
uniform float uRadius;     // world units
uniform float uPixelScale; // viewport height / (2 tan(fovY / 2))
flat out float vKind;
void main()
{
    vKind = aKind;
    gl_Position = uViewProjection * vec4(aPosition, 1.0);
    gl_PointSize = max(2.0 * uRadius * uPixelScale / max(gl_Position.w, 1e-6), 1.5);
}
)glsl";

const char* const kPointFragmentShader = R"glsl(#version 330 core
flat in float vKind;
uniform vec3 uLightView; // towards the light, in camera space, unit length
out vec4 fragColor;
void main()
{
    vec2 p = gl_PointCoord * 2.0 - 1.0;
    float r2 = dot(p, p);
    if (r2 > 1.0)
        discard;
    // A sphere's normal in camera space (y up on the screen), lit softly.
    vec3 n = vec3(p.x, -p.y, sqrt(1.0 - r2));
    vec3 color = vKind > 1.5 ? vec3(0.78, 0.88, 1.0) : vec3(0.96, 0.97, 1.0);
    float light = 0.55 + 0.45 * max(dot(n, uLightView), 0.0);
    fragColor = vec4(color * light, 1.0);
}
)glsl";

namespace {

GLuint compileStage(GLenum type, const char* source) {
    const GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
        std::vector<char> log(size_t(std::max(length, 1)), '\0');
        glGetShaderInfoLog(shader, length, nullptr, log.data());
        glDeleteShader(shader);
        throw GlError(std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                      " shader: does not compile: " + log.data());
    }
    return shader;
}

} // namespace

ShaderProgram::ShaderProgram(const char* vertexSource, const char* fragmentSource) {
    const GLuint vs = compileStage(GL_VERTEX_SHADER, vertexSource);
    GLuint fs = 0;
    try {
        fs = compileStage(GL_FRAGMENT_SHADER, fragmentSource);
    } catch (...) {
        glDeleteShader(vs);
        throw;
    }
    mId = glCreateProgram();
    glAttachShader(mId, vs);
    glAttachShader(mId, fs);
    glLinkProgram(mId);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = GL_FALSE;
    glGetProgramiv(mId, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetProgramiv(mId, GL_INFO_LOG_LENGTH, &length);
        std::vector<char> log(size_t(std::max(length, 1)), '\0');
        glGetProgramInfoLog(mId, length, nullptr, log.data());
        glDeleteProgram(mId);
        throw GlError(std::string("shader program: does not link: ") + log.data());
    }
}

ShaderProgram::~ShaderProgram() {
    if (mId)
        glDeleteProgram(mId);
}

} // namespace render
} // namespace sph
