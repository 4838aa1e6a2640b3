#version 330 core
// Only depth is written; the colour output exists because a program needs a fragment stage.
out vec4 frag_color;

void main() { frag_color = vec4(1.0); }
