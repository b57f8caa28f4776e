// A shared object that is not a pipe plugin.
extern "C" int not_a_plugin() { return 42; }
