# Velocity-solver sources (owned by the velocity work).
set(PYRO_CORE_VELOCITY_SOURCES)
