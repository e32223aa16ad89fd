"""What the emulated laboratory (``dcfpb.lab``) and the diagnosis (``dcfpb.diagnosis``) share.

* ``measured``      the measured-test format: ``MeasuredTest``, reader with clear errors, atomic writer;
* ``laws``          friction laws with a strength per dependency factor (``scaled_law``);
* ``effect_names``  the names of the unmodelled effects (``EFFECT_NAMES``, ``DEFAULT_ON``).

Both packages import these modules; neither imports the other's internals through them, so the
rig does not depend on the diagnosis.
"""
