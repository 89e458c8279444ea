"""Write the example datasets shipped in examples/data (simulated, see castorlab.trials.examples).

python examples/make_example_dataset.py [OUTPUT_DIR]
"""

import sys
from pathlib import Path

from castorlab.trials.examples import make_kick_test_dataset, make_rig_dataset, make_wheelchair_dataset


def main(argv):
    out = Path(argv[1]) if len(argv) > 1 else Path(__file__).resolve().parent / "data"
    print("wrote", make_rig_dataset(out / "rig")["manifest"])
    print("wrote", make_wheelchair_dataset(out / "wheelchair"))
    print("wrote", make_kick_test_dataset(out / "kick-test"))


if __name__ == "__main__":
    main(sys.argv)
