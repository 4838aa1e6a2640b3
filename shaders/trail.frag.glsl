#version 330 core
in float v_age;

uniform vec4 u_color;  // sRGB colour and opacity of the newest part

out vec4 frag_color;

void main() { frag_color = vec4(u_color.rgb, u_color.a * v_age * v_age); }
