import sys

from dehb_io.launch import main

sys.exit(main())
