// Vertex stage of the patch programs: control points pass through to the tessellation stages.
in vec3 in_position;
out Control { vec3 pos; } vout;

void main() {
    vout.pos = in_position;
}
