# kinematics's sections of the configuration: structs, defaults and the table of their keys,
# header-only, so that core's reader and writer are made of them without a link to kinematics.
mmprint_config_section(kinematics)
