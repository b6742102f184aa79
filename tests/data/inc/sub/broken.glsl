// broken.glsl: the error is on line 4
float broken() {
    float x = 1.0;
    return x + undefinedThing;
}
