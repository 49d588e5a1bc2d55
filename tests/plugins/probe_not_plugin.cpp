// An ordinary shared library, not a mavex plugin.
extern "C" __attribute__((visibility("default"))) int probe_answer() { return 42; }
