// A shared library that is not a STAR plugin: it has no star_plugin_export symbol.
extern "C" int startest_not_a_plugin() { return 42; }
