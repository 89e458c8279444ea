"""Hypothesis strategies for castor designs and states away from singular states."""

from hypothesis import strategies as st

DESIGN = dict(
    cant=st.floats(-0.6, 0.6),
    rake=st.floats(-0.6, 0.6),
    bank=st.floats(-0.5, 0.5),
    wheel_radius=st.floats(0.02, 0.3),
    stem_length=st.floats(0.0, 0.3),
    trail=st.floats(0.01, 0.2),
    lateral_trail=st.floats(-0.05, 0.05),
)
designs = st.fixed_dictionaries(DESIGN)
normal_forces = st.floats(0.0, 2000.0)
rolling = st.floats(0.0, 0.1)
