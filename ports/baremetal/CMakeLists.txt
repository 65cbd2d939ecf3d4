# Cortex-M7 self-test image: filled in by the bare-metal work.
