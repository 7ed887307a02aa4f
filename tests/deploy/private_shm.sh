#!/bin/sh
# private_shm.sh COMMAND...: runs COMMAND with a /dev/shm of its own (an empty tmpfs), as a
# container without --ipc=host has. Call it under `unshare --ipc --mount` (the mount stays private).
set -eu
mount -t tmpfs -o size=64m,mode=1777 uwb_private_shm /dev/shm
exec "$@"
