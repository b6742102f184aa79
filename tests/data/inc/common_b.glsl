#ifndef COMMON_B
#define COMMON_B
float bValue() { return 0.5; }
#endif
