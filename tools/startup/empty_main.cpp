// An empty main linked exactly as clshade is (the same libraries, every
// shared one kept as a dependency): its run time is what loading those
// libraries costs before any of clshade's code runs. tools/bench_startup.sh
// compares it with `clshade --help` and a small render (docs/performance.md).
int main() { return 0; }
