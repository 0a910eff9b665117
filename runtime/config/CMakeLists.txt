# runtime's section of the configuration (print:): structs, defaults and the table of their
# keys, header-only, so that core's reader and writer are made of them without a link to runtime.
mmprint_config_section(runtime)
