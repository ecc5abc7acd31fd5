import os

import matplotlib

matplotlib.use("Agg")

from hypothesis import settings  # noqa: E402

# "ci" explores new inputs every run (a failure prints the blob that replays it:
# @reproduce_failure, or --hypothesis-seed); "replay" is the same budget, derandomized.
settings.register_profile("ci", deadline=None, max_examples=60, derandomize=False, print_blob=True)
settings.register_profile("replay", deadline=None, max_examples=60, derandomize=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
