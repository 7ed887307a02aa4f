# uwb-autocal in a container: one image for every participant, run as the unprivileged user `uwb`;
# the first argument picks the role (deploy/entrypoint.sh: devices, bridge, calibrator, localizer,
# sim, launch, ctl, discovery).
#
#   docker build -f deploy/Dockerfile -t uwb-autocal:0.1 .       # from the repository root
#   podman build -f deploy/Dockerfile -t uwb-autocal:0.1 .       # the same (make test-containers)
#   docker compose -f deploy/compose.yaml up                      # see deploy/README.md
#
# Two stages. `build`: Debian 12, the packages of `scripts/setup.sh build` (compilers, -dev
# packages, fastddsgen: what `make demo` installs less its plotting), the project built and installed.
# `runtime` (the image): Debian 12, the shared libraries the executables link and fastdds-tools,
# the executables in /opt/uwb/bin; no compiler, no headers. The package layers come before the
# source copy, so a change of the sources rebuilds from `COPY . /usr/src/uwb-autocal` on.
# The build context is the repository without build*/ and .git (.dockerignore at its root, which
# docker and podman both read).

# ---- build -----------------------------------------------------------------------------------------
FROM debian:bookworm AS build

ARG DEBIAN_FRONTEND=noninteractive
ARG JOBS=2

# The one list of Debian packages: scripts/setup.sh installs whatever of it is missing.
COPY scripts/setup.sh /usr/local/share/uwb/setup.sh
RUN bash /usr/local/share/uwb/setup.sh build \
 && rm -rf /var/lib/apt/lists/*

# Build and install (tests and benchmarks off: the image runs the participants). The runtime stage
# copies /opt/uwb/bin (the executables) and /opt/uwb/share (QoS profiles, IDL); the libraries,
# headers and CMake package stay here (`--target build` for an image to build against).
COPY . /usr/src/uwb-autocal
RUN test ! -e /usr/src/uwb-autocal/build \
 && cmake -S /usr/src/uwb-autocal -B /tmp/uwb-build -DCMAKE_BUILD_TYPE=RelWithAsserts \
      -DUWB_BUILD_TESTS=OFF -DUWB_BUILD_BENCH=OFF \
 && cmake --build /tmp/uwb-build -j "${JOBS}" \
 && cmake --install /tmp/uwb-build --prefix /opt/uwb \
 && rm -rf /tmp/uwb-build

# ---- runtime ---------------------------------------------------------------------------------------
FROM debian:bookworm AS runtime

ARG DEBIAN_FRONTEND=noninteractive

# The shared libraries of the executables (Fast DDS and Fast CDR, Ceres, yaml-cpp, SQLite, spdlog,
# fmt) and fastdds-tools for the discovery role; the unprivileged user, in dialout for real
# DWM1001 serial devices (/dev/ttyACM*), and the calibrator's state folder.
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libceres3 libyaml-cpp0.7 libsqlite3-0 libspdlog1.10 libfmt9 fastdds-tools \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --create-home --home-dir /home/uwb --shell /usr/sbin/nologin --groups dialout uwb \
 && install -d -o uwb -g uwb /var/lib/uwb

COPY --from=build /opt/uwb/bin /opt/uwb/bin
COPY --from=build /opt/uwb/share /opt/uwb/share
COPY deploy/entrypoint.sh /usr/local/bin/uwb-entrypoint
COPY deploy/demo.yaml /etc/uwb/deployment.yaml
# Every executable finds its libraries (a missing package fails the build here, not in the field).
RUN if ldd /opt/uwb/bin/* | grep 'not found'; then exit 1; fi

USER uwb
WORKDIR /home/uwb

ENV UWB_BIN_DIR=/opt/uwb/bin \
    UWB_CONFIG=/etc/uwb/deployment.yaml \
    UWB_PARTICIPANT_PROFILE=udp_only
# Without arguments: the whole simulated demo in this one container (deploy/demo.yaml).
# deploy/compose.yaml mounts its own deployment file over /etc/uwb/deployment.yaml.
ENTRYPOINT ["/usr/local/bin/uwb-entrypoint"]
CMD ["launch"]
