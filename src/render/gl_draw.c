/* Drawing a posed scene with OpenGL 3.3 core: a shadow map of the key light, then each view
 * into its strip of a multisampled framebuffer (a soft gradient behind, lit meshes, contact
 * dots on top), resolved and read back. Lighting is a three-light studio set-up an animator
 * knows (key with a soft PCF shadow, fill, sky/ground ambient), shaded in linear colour and
 * written as sRGB. */
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "render/gl_internal.h"

static const char *const LIT_VS =
    "#version 330 core\n"
    "layout(location = 0) in vec3 a_pos;\n"
    "layout(location = 1) in vec3 a_nrm;\n"
    "layout(location = 2) in vec4 a_col;\n"
    "uniform mat4 u_viewproj, u_light;\n"
    "out vec3 v_pos, v_nrm; out vec4 v_col, v_light;\n"
    "void main() {\n"
    "  v_pos = a_pos; v_nrm = a_nrm; v_col = a_col; v_light = u_light * vec4(a_pos, 1.0);\n"
    "  gl_Position = u_viewproj * vec4(a_pos, 1.0);\n"
    "}\n";

/* Two-sided by winding (meshes may be open: the mug's rim), Blinn-Phong specular from the
 * roughness. */
static const char *const LIT_FS =
    "#version 330 core\n"
    "in vec3 v_pos, v_nrm; in vec4 v_col, v_light;\n"
    "uniform vec3 u_eye, u_key, u_fill, u_viewdir; uniform int u_ortho;\n"
    "uniform sampler2DShadow u_shadow; uniform float u_use_shadow, u_grey, u_texel;\n"
    "out vec4 o_col;\n"
    "float lit_fraction(float ndl) {\n"
    "  vec3 p = v_light.xyz / v_light.w * 0.5 + 0.5;\n"
    "  if (u_use_shadow < 0.5 || any(lessThan(p, vec3(0.0))) || any(greaterThan(p, vec3(1.0)))) return 1.0;\n"
    "  float bias = 0.0008 + 0.002 * (1.0 - ndl), s = 0.0;\n"
    "  vec2 d = vec2(u_texel * 1.5);\n"
    "  s += texture(u_shadow, vec3(p.xy + vec2(-d.x, -d.y * 0.4), p.z - bias));\n"
    "  s += texture(u_shadow, vec3(p.xy + vec2(d.x * 0.4, -d.y), p.z - bias));\n"
    "  s += texture(u_shadow, vec3(p.xy + vec2(d.x, d.y * 0.4), p.z - bias));\n"
    "  s += texture(u_shadow, vec3(p.xy + vec2(-d.x * 0.4, d.y), p.z - bias));\n"
    "  return s * 0.25;\n"
    "}\n"
    "void main() {\n"
    "  vec3 n = normalize(v_nrm);\n"

    "  vec3 v = u_ortho == 1 ? u_viewdir : normalize(u_eye - v_pos);\n"
    "  if (!gl_FrontFacing) n = -n; /* the inside of an open mesh */\n"
    "  vec3 base = v_col.rgb; float rough = clamp(v_col.a, 0.05, 1.0);\n"
    "  float ndl = max(dot(n, u_key), 0.0), sh = ndl > 0.0 ? lit_fraction(ndl) : 1.0;\n"
    "  vec3 amb = mix(vec3(0.20, 0.18, 0.16), vec3(0.36, 0.40, 0.46), n.z * 0.5 + 0.5);\n"
    "  float fill = max(dot(n, u_fill), 0.0);\n"
    "  vec3 h = normalize(u_key + v);\n"
    "  float spec = pow(max(dot(n, h), 0.0), mix(90.0, 6.0, rough)) * 0.35 * (1.0 - rough) * ndl * sh;\n"
    "  float rv = 1.0 - max(dot(n, v), 0.0), rim = rv * rv * rv * 0.12;\n"
    "  vec3 c = base * (amb + vec3(1.0, 0.97, 0.92) * 0.95 * ndl * sh + vec3(0.55, 0.62, 0.75) * 0.35 * fill)\n"
    "         + vec3(spec) + vec3(rim);\n"
    "  float l = dot(c, vec3(0.2126, 0.7152, 0.0722));\n"
    "  c = mix(c, vec3(0.22 + 0.62 * l), u_grey);\n"
    "  o_col = vec4(sqrt(clamp(c, 0.0, 1.0)), 1.0); /* gamma 2: sRGB's 2.2 without pow */\n"
    "}\n";

static const char *const DEPTH_VS = "#version 330 core\n"
                                    "layout(location = 0) in vec3 a_pos;\n"
                                    "uniform mat4 u_light;\n"
                                    "void main() { gl_Position = u_light * vec4(a_pos, 1.0); }\n";
static const char *const DEPTH_FS = "#version 330 core\nvoid main() {}\n";

/* Contact points: round dots of a fixed size in pixels, over everything. */
static const char *const DOTS_VS = "#version 330 core\n"
                                   "layout(location = 0) in vec3 a_pos;\n"
                                   "uniform mat4 u_viewproj; uniform float u_size;\n"
                                   "void main() { gl_Position = u_viewproj * vec4(a_pos, 1.0); gl_PointSize = u_size; }\n";
static const char *const DOTS_FS =
    "#version 330 core\n"
    "out vec4 o_col;\n"
    "void main() {\n"
    "  float r = length(gl_PointCoord - vec2(0.5)) * 2.0;\n"
    "  if (r > 1.0) discard;\n"
    "  o_col = r > 0.7 ? vec4(0.12, 0.02, 0.02, 1.0) : vec4(0.95, 0.10, 0.12, 1.0);\n"
    "}\n";

/* The backdrop: one triangle over the view, a gentle vertical gradient. */
static const char *const BG_VS = "#version 330 core\n"
                                 "out float v_y;\n"
                                 "void main() {\n"
                                 "  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);\n"
                                 "  v_y = p.y * 0.5 + 0.5; gl_Position = vec4(p, 0.999, 1.0);\n"
                                 "}\n";
static const char *const BG_FS = "#version 330 core\n"
                                 "in float v_y; uniform float u_grey; out vec4 o_col;\n"
                                 "void main() {\n"
                                 "  vec3 c = mix(vec3(0.965, 0.965, 0.960), vec3(0.835, 0.865, 0.905), v_y);\n"
                                 "  o_col = vec4(mix(c, vec3(dot(c, vec3(0.333))), u_grey), 1.0);\n"
                                 "}\n";

/* Anti-aliasing after the fact (after Lottes' FXAA): where the luminance has an edge, blend
 * along it. llvmpipe shades every sample of a multisampled pixel, so 4x MSAA costs it about
 * three times the frame; this pass costs a tenth of one. */
static const char *const FXAA_VS = "#version 330 core\n"
                                   "out vec2 v_uv;\n"
                                   "void main() {\n"
                                   "  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);\n"
                                   "  v_uv = p * 0.5 + 0.5; gl_Position = vec4(p, 0.0, 1.0);\n"
                                   "}\n";
static const char *const FXAA_FS =
    "#version 330 core\n"
    "in vec2 v_uv; uniform sampler2D u_img; uniform vec2 u_px; out vec4 o_col;\n"
    "const vec3 L = vec3(0.299, 0.587, 0.114);\n"
    "vec3 at(vec2 d) { return texture(u_img, v_uv + d * u_px).rgb; }\n"
    "void main() {\n"
    "  vec3 m = at(vec2(0.0));\n"
    "  float nw = dot(at(vec2(-1.0, -1.0)), L), ne = dot(at(vec2(1.0, -1.0)), L);\n"
    "  float sw = dot(at(vec2(-1.0, 1.0)), L), se = dot(at(vec2(1.0, 1.0)), L), lm = dot(m, L);\n"
    "  float lo = min(lm, min(min(nw, ne), min(sw, se))), hi = max(lm, max(max(nw, ne), max(sw, se)));\n"
    "  if (hi - lo < max(0.03, hi * 0.1)) { o_col = vec4(m, 1.0); return; }\n"
    "  vec2 dir = vec2((sw + se) - (nw + ne), (nw + sw) - (ne + se));\n"
    "  float reduce = max((nw + ne + sw + se) * 0.03125, 1.0 / 128.0);\n"
    "  dir = clamp(dir / (min(abs(dir.x), abs(dir.y)) + reduce), vec2(-8.0), vec2(8.0));\n"
    "  vec3 a = 0.5 * (at(dir * (1.0 / 3.0 - 0.5)) + at(dir * (2.0 / 3.0 - 0.5)));\n"
    "  vec3 b = 0.5 * a + 0.25 * (at(dir * -0.5) + at(dir * 0.5));\n"
    "  float lb = dot(b, L);\n"
    "  o_col = vec4(lb < lo || lb > hi ? a : b, 1.0);\n"
    "}\n";

/* ---- programs ---- */

static GLuint compile(GLenum type, const char *src, hands_error *err)
{
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, NULL);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[256] = "";
        glGetShaderInfoLog(s, sizeof log, NULL, log);
        hands__fail(err, HANDS_ERR_INTERNAL, "OpenGL: a shader does not compile: %s", log);
        glDeleteShader(s);
        return 0;
    }
    return s;
}

static GLuint program(const char *vs, const char *fs, hands_error *err)
{
    GLuint v = compile(GL_VERTEX_SHADER, vs, err), f = v ? compile(GL_FRAGMENT_SHADER, fs, err) : 0;
    if (!f) {
        glDeleteShader(v);
        return 0;
    }
    GLuint p = glCreateProgram();
    glAttachShader(p, v), glAttachShader(p, f);
    glLinkProgram(p);
    glDeleteShader(v), glDeleteShader(f);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[256] = "";
        glGetProgramInfoLog(p, sizeof log, NULL, log);
        glDeleteProgram(p);
        hands__fail(err, HANDS_ERR_INTERNAL, "OpenGL: a program does not link: %s", log);
        return 0;
    }
    return p;
}

static void setup_buffers(rs_gl *g)
{
    glGenVertexArrays(1, &g->vao);
    glGenBuffers(1, &g->vbo), glGenBuffers(1, &g->ibo);
    glBindVertexArray(g->vao);
    glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g->ibo);
    glEnableVertexAttribArray(0), glEnableVertexAttribArray(1), glEnableVertexAttribArray(2);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(rs_vertex), (void *)offsetof(rs_vertex, p));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(rs_vertex), (void *)offsetof(rs_vertex, n));
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(rs_vertex), (void *)offsetof(rs_vertex, c));
    glGenVertexArrays(1, &g->dot_vao);
    glGenBuffers(1, &g->dot_vbo);
    glBindVertexArray(g->dot_vao);
    glBindBuffer(GL_ARRAY_BUFFER, g->dot_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, NULL);
    glGenVertexArrays(1, &g->bg_vao);
    glBindVertexArray(0);
}

static hands_status setup_shadow(rs_gl *g, hands_error *err)
{
    glGenTextures(1, &g->shadow_tex);
    glBindTexture(GL_TEXTURE_2D, g->shadow_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, RS_SHADOW_SIZE, RS_SHADOW_SIZE, 0, GL_DEPTH_COMPONENT,
                 GL_UNSIGNED_INT, NULL);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glGenFramebuffers(1, &g->shadow_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, g->shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, g->shadow_tex, 0);
    glDrawBuffer(GL_NONE), glReadBuffer(GL_NONE);
    GLenum s = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return s == GL_FRAMEBUFFER_COMPLETE
               ? HANDS_OK
               : hands__fail(err, HANDS_ERR_INTERNAL, "OpenGL: the shadow framebuffer is incomplete (0x%x)", s);
}

hands_status rs_gl_setup(rs_gl *g, hands_error *err)
{
    g->lit = program(LIT_VS, LIT_FS, err);
    g->depth = g->lit ? program(DEPTH_VS, DEPTH_FS, err) : 0;
    g->dots = g->depth ? program(DOTS_VS, DOTS_FS, err) : 0;
    g->bg = g->dots ? program(BG_VS, BG_FS, err) : 0;
    g->fxaa = g->bg ? program(FXAA_VS, FXAA_FS, err) : 0;
    if (!g->fxaa)
        return err ? err->code : HANDS_ERR_INTERNAL;
    glGetIntegerv(GL_MAX_SAMPLES, &g->max_samples);
    setup_buffers(g);
    return setup_shadow(g, err);
}

static void free_targets(rs_gl *g)
{
    GLuint fb[3] = {g->fbo_ms, g->fbo_tex, g->fbo}, rb[4] = {g->rb_color_ms, g->rb_depth_ms, g->rb_depth, g->rb_color};
    glDeleteFramebuffers(3, fb);
    glDeleteRenderbuffers(4, rb);
    glDeleteTextures(1, &g->tex_color);
    g->fbo_ms = g->fbo_tex = g->fbo = g->rb_color_ms = g->rb_depth_ms = g->rb_depth = g->rb_color = g->tex_color = 0;
    g->fb_w = g->fb_h = 0;
}

void rs_gl_teardown(rs_gl *g)
{
    free_targets(g);
    GLuint p[5] = {g->lit, g->depth, g->dots, g->bg, g->fxaa};
    for (int i = 0; i < 5; i++)
        if (p[i])
            glDeleteProgram(p[i]);
    GLuint va[3] = {g->vao, g->dot_vao, g->bg_vao}, b[3] = {g->vbo, g->ibo, g->dot_vbo};
    glDeleteVertexArrays(3, va);
    glDeleteBuffers(3, b);
    glDeleteFramebuffers(1, &g->shadow_fbo);
    glDeleteTextures(1, &g->shadow_tex);
}

/* ---- framebuffers ---- */

static GLenum attach(GLuint fbo, GLenum point, GLuint rb)
{
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, point, GL_RENDERBUFFER, rb);
    return glCheckFramebufferStatus(GL_FRAMEBUFFER);
}

static GLuint renderbuffer(int samples, GLenum format, int w, int h)
{
    GLuint rb;
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, w, h);
    return rb;
}

/* The framebuffers for w x h: multisampled colour and depth (when samples >= 2) resolved into a
 * colour texture (drawn into directly without MSAA), and the anti-aliased picture. */
static hands_status targets(rs_gl *g, int w, int h, int samples, hands_error *err)
{
    samples = samples > g->max_samples ? g->max_samples : samples < 2 ? 0 : samples;
    if (g->fb_w == w && g->fb_h == h && g->fb_samples == samples)
        return HANDS_OK;
    free_targets(g);
    GLenum ok = GL_FRAMEBUFFER_COMPLETE, st[5] = {ok, ok, ok, ok, ok};
    if (samples) {
        glGenFramebuffers(1, &g->fbo_ms);
        g->rb_color_ms = renderbuffer(samples, GL_RGBA8, w, h);
        g->rb_depth_ms = renderbuffer(samples, GL_DEPTH_COMPONENT24, w, h);
        st[0] = attach(g->fbo_ms, GL_COLOR_ATTACHMENT0, g->rb_color_ms);
        st[1] = attach(g->fbo_ms, GL_DEPTH_ATTACHMENT, g->rb_depth_ms);
    }
    glGenTextures(1, &g->tex_color);
    glBindTexture(GL_TEXTURE_2D, g->tex_color);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, NULL);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glGenFramebuffers(1, &g->fbo_tex);
    glBindFramebuffer(GL_FRAMEBUFFER, g->fbo_tex);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, g->tex_color, 0);
    g->rb_depth = renderbuffer(0, GL_DEPTH_COMPONENT24, w, h);
    st[2] = attach(g->fbo_tex, GL_DEPTH_ATTACHMENT, g->rb_depth);
    glGenFramebuffers(1, &g->fbo);
    g->rb_color = renderbuffer(0, GL_RGBA8, w, h);
    st[3] = attach(g->fbo, GL_COLOR_ATTACHMENT0, g->rb_color);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    for (int i = 0; i < 4; i++)
        if (st[i] != GL_FRAMEBUFFER_COMPLETE) {
            free_targets(g);
            return hands__fail(err, HANDS_ERR_INTERNAL, "OpenGL: a %d x %d framebuffer (%d samples) is incomplete",
                               w, h, samples);
        }
    g->fb_w = w, g->fb_h = h, g->fb_samples = samples;
    return HANDS_OK;
}

/* ---- drawing ---- */

static void upload(rs_gl *g, const rs_draw *d, const float (*contacts)[3], int n)
{
    glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof(rs_vertex) * (size_t)d->vertex_count, d->v, GL_STREAM_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g->ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(uint32_t) * (size_t)d->index_count, d->idx, GL_STREAM_DRAW);
    if (n > 0) {
        glBindBuffer(GL_ARRAY_BUFFER, g->dot_vbo);
        glBufferData(GL_ARRAY_BUFFER, 12 * (size_t)n, contacts, GL_STREAM_DRAW);
    }
}

/* The key light's camera: an orthographic box around the framed objects (and some table
 * around them for the shadow to fall on), looking along the light. */
static void light_matrix(const rs_frame_box *b, const vec3 key, mat4 out)
{
    vec3 c, eye, up = {0, 0, 1};
    glm_vec3_center((float *)b->lo, (float *)b->hi, c);
    float r = 0.5f * glm_vec3_distance((float *)b->lo, (float *)b->hi) * 2.2f + 0.02f;
    float far = 0.5f * glm_vec3_distance((float *)b->scene_lo, (float *)b->scene_hi) +
                glm_vec3_distance(c, (float *)b->scene_lo) + 0.1f;
    glm_vec3_scale((float *)key, far, eye);
    glm_vec3_add(c, eye, eye);
    if (fabsf(key[2]) > 0.99f)
        glm_vec3_copy((vec3){0, 1, 0}, up);
    mat4 view, proj;
    glm_lookat(eye, c, up, view);
    glm_ortho(-r, r, -r, r, 0.01f, 2 * far, proj);
    glm_mat4_mul(proj, view, out);
}

static void draw_shadow(rs_gl *g, const rs_draw *d, mat4 light)
{
    glBindFramebuffer(GL_FRAMEBUFFER, g->shadow_fbo);
    glViewport(0, 0, RS_SHADOW_SIZE, RS_SHADOW_SIZE);
    glClear(GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glUseProgram(g->depth);
    glUniformMatrix4fv(glGetUniformLocation(g->depth, "u_light"), 1, GL_FALSE, (float *)light);
    glBindVertexArray(g->vao);
    glDrawElements(GL_TRIANGLES, d->index_count, GL_UNSIGNED_INT, NULL);
}

static void set_lit_uniforms(rs_gl *g, const rs_camera *c, const hands_render_options *o, mat4 light,
                             const vec3 key)
{
    GLuint p = g->lit;
    mat4 vp;
    glm_mat4_mul((vec4 *)c->proj, (vec4 *)c->view, vp);
    vec3 fill = {0.75f, -0.45f, 0.3f}, vdir = {c->view[0][2], c->view[1][2], c->view[2][2]};
    glm_vec3_normalize(fill);
    glUseProgram(p);
    glUniformMatrix4fv(glGetUniformLocation(p, "u_viewproj"), 1, GL_FALSE, (float *)vp);
    glUniformMatrix4fv(glGetUniformLocation(p, "u_light"), 1, GL_FALSE, (float *)light);
    glUniform3fv(glGetUniformLocation(p, "u_eye"), 1, c->eye);
    glUniform3fv(glGetUniformLocation(p, "u_key"), 1, key);
    glUniform3fv(glGetUniformLocation(p, "u_fill"), 1, fill);
    glUniform3fv(glGetUniformLocation(p, "u_viewdir"), 1, vdir);
    glUniform1i(glGetUniformLocation(p, "u_ortho"), o->views[0] == HANDS_VIEW_PERSP ? 0 : 1);
    glUniform1i(glGetUniformLocation(p, "u_shadow"), 0);
    glUniform1f(glGetUniformLocation(p, "u_use_shadow"), o->shadows ? 1.0f : 0.0f);
    glUniform1f(glGetUniformLocation(p, "u_grey"), (float)o->grey);
    glUniform1f(glGetUniformLocation(p, "u_texel"), 1.0f / RS_SHADOW_SIZE);
}

static void draw_view(rs_gl *g, const rs_draw *d, const rs_camera *c, const hands_render_options *o, int i,
                      mat4 light, const vec3 key, int dots)
{
    /* GL counts rows from the bottom; every view spans the full height, so y is 0 either way */
    glViewport(c->x, 0, c->w, c->h);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(g->bg);
    glUniform1f(glGetUniformLocation(g->bg, "u_grey"), (float)o->grey);
    glBindVertexArray(g->bg_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glEnable(GL_DEPTH_TEST);
    hands_render_options one = *o;
    one.views[0] = o->views[i]; /* u_ortho follows the view being drawn */
    set_lit_uniforms(g, c, &one, light, key);
    glBindVertexArray(g->vao);
    glDrawElements(GL_TRIANGLES, d->index_count, GL_UNSIGNED_INT, NULL);
    if (dots > 0) {
        mat4 vp;
        glm_mat4_mul((vec4 *)c->proj, (vec4 *)c->view, vp);
        glDisable(GL_DEPTH_TEST);
        glUseProgram(g->dots);
        glUniformMatrix4fv(glGetUniformLocation(g->dots, "u_viewproj"), 1, GL_FALSE, (float *)vp);
        glUniform1f(glGetUniformLocation(g->dots, "u_size"), c->h > 400 ? 11.0f : 7.0f);
        glBindVertexArray(g->dot_vao);
        glDrawArrays(GL_POINTS, 0, dots);
    }
}

/* The finished picture: the multisampled one resolved, then (fxaa) the FXAA pass. */
static void finish(rs_gl *g, int w, int h, int fxaa)
{
    if (g->fb_samples) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, g->fbo_ms);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g->fbo_tex);
        glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    if (!fxaa) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, g->fbo_tex);
        return;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, g->fbo);
    glViewport(0, 0, w, h);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(g->fxaa);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, g->tex_color);
    glUniform1i(glGetUniformLocation(g->fxaa, "u_img"), 1);
    glUniform2f(glGetUniformLocation(g->fxaa, "u_px"), 1.0f / w, 1.0f / h);
    glBindVertexArray(g->bg_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindTexture(GL_TEXTURE_2D, 0); /* the next frame draws into it */
    glActiveTexture(GL_TEXTURE0);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g->fbo);
}

/* Reads the picture back top row first. */
static hands_status read_back(rs_gl *g, int w, int h, int fxaa, unsigned char *rgb, hands_error *err)
{
    finish(g, w, h, fxaa);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb);
    size_t row = 3 * (size_t)w;
    if (row > g->row_cap) {
        unsigned char *r = realloc(g->row, row);
        if (!r)
            return hands__fail(err, HANDS_ERR_NO_MEMORY, "render: no memory");
        g->row = r, g->row_cap = row;
    }
    for (int y = 0; y < h / 2; y++) {
        unsigned char *a = rgb + row * (size_t)y, *b = rgb + row * (size_t)(h - 1 - y);
        memcpy(g->row, a, row), memcpy(a, b, row), memcpy(b, g->row, row);
    }
    GLenum e = glGetError();
    return e == GL_NO_ERROR ? HANDS_OK : hands__fail(err, HANDS_ERR_INTERNAL, "OpenGL: error 0x%04x while drawing", e);
}

hands_status rs_gl_render(rs_gl *g, const rs_draw *d, const rs_frame_box *b, const hands_render_options *o,
                          const float (*contacts)[3], int n, unsigned char *rgb, hands_error *err)
{
    hands_status st = rs_gl_current(g, err);
    /* samples < 0: 4x MSAA on a GPU; on the CPU (llvmpipe shades every sample) FXAA instead */
    int samples = o->samples >= 0 ? o->samples : g->software ? 0 : 4;
    int fxaa = o->samples < 0 ? g->software : 0;
    if (st == HANDS_OK)
        st = targets(g, o->width, o->height, samples, err);
    if (st != HANDS_OK)
        return st;
    while (glGetError() != GL_NO_ERROR)
        ;
    vec3 key = {-0.38f, -0.52f, 0.90f};
    glm_vec3_normalize(key);
    mat4 light;
    light_matrix(b, key, light);
    upload(g, d, contacts, n);
    glEnable(GL_PROGRAM_POINT_SIZE);
    glDisable(GL_CULL_FACE);
    if (o->shadows)
        draw_shadow(g, d, light);
    glBindFramebuffer(GL_FRAMEBUFFER, g->fb_samples ? g->fbo_ms : g->fbo_tex);
    glViewport(0, 0, o->width, o->height);
    glClearColor(1, 1, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, g->shadow_tex);
    for (int i = 0; i < o->view_count; i++) {
        rs_camera c;
        rs_camera_make(o, i, b, &c);
        draw_view(g, d, &c, o, i, light, key, o->contacts ? n : 0);
    }
    return read_back(g, o->width, o->height, fxaa, rgb, err);
}
