# uwb-autocal in a container: Debian 12, the Debian packages of scripts/setup.sh (the same set
# `make demo` installs), the project built with CMake and installed under /opt/uwb, run as the
# unprivileged user `uwb`. One image for every participant; the first argument picks the role
# (deploy/entrypoint.sh: devices, bridge, calibrator, localizer, sim, launch, ctl, discovery).
#
#   docker build -f deploy/Dockerfile -t uwb-autocal:0.1 .       # from the repository root
#   docker compose -f deploy/compose.yaml up                      # see deploy/README.md
#
# Checked without a container engine by scripts/check_dockerfile.py (make test).
FROM debian:bookworm

ARG DEBIAN_FRONTEND=noninteractive
ARG JOBS=2

# The one list of Debian packages: scripts/setup.sh installs whatever of it is missing.
COPY scripts/setup.sh /usr/local/share/uwb/setup.sh
RUN bash /usr/local/share/uwb/setup.sh \
 && rm -rf /var/lib/apt/lists/*

# Build and install (tests and benchmarks off: the image runs the participants).
COPY . /usr/src/uwb-autocal
RUN cmake -S /usr/src/uwb-autocal -B /tmp/uwb-build -DCMAKE_BUILD_TYPE=RelWithAsserts \
      -DUWB_BUILD_TESTS=OFF -DUWB_BUILD_BENCH=OFF \
 && cmake --build /tmp/uwb-build -j "${JOBS}" \
 && cmake --install /tmp/uwb-build --prefix /opt/uwb \
 && install -m 0755 /usr/src/uwb-autocal/deploy/entrypoint.sh /usr/local/bin/uwb-entrypoint \
 && install -D -m 0644 /usr/src/uwb-autocal/deploy/demo.yaml /etc/uwb/deployment.yaml \
 && rm -rf /tmp/uwb-build

# The unprivileged user; dialout for real DWM1001 serial devices (/dev/ttyACM*).
RUN useradd --system --create-home --home-dir /home/uwb --shell /usr/sbin/nologin --groups dialout uwb \
 && install -d -o uwb -g uwb /var/lib/uwb
USER uwb
WORKDIR /home/uwb

ENV UWB_BIN_DIR=/opt/uwb/bin \
    UWB_CONFIG=/etc/uwb/deployment.yaml \
    UWB_PARTICIPANT_PROFILE=udp_only
# Without arguments: the whole simulated demo in this one container (deploy/demo.yaml).
# deploy/compose.yaml mounts its own deployment file over /etc/uwb/deployment.yaml.
ENTRYPOINT ["/usr/local/bin/uwb-entrypoint"]
CMD ["launch"]
