#version 330
out float f_depth;
void main() { f_depth = gl_FragCoord.z; }
