#version 330
uniform mat4 u_mvp;
in vec3 in_pos;
void main() {
    vec4 p = u_mvp * vec4(in_pos, 1.0);
    p.z -= 0.0004 * p.w;   // a little toward the camera, so the lines win the depth test
    gl_Position = p;
}
