import os
import sys
from pathlib import Path

# One BLAS thread: the tests run in one process on a shared 2-core machine, where OpenBLAS's
# threads contend (a 480 x 480 Hermitian eigh of tests/reference_beam.py took 6 s with them
# under load, 0.1 s without). Set before numpy is first imported; an explicit setting wins.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

sys.path.insert(0, str(Path(__file__).parent))
