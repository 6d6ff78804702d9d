# A pickup on command in `carry`: a pickup of an unknown object is refused, the pickup of the
# box in front of the robot is accepted, the box is picked and held, then released (an object
# out of reach is refused in tests/closed_loop/carry_test.cpp).
name: pickup on command in carry
timeout: 900
steps:
  - command: {kind: set_clock, clock: fast}
  - command: {kind: pickup, object: unicorn}
    expect: {code: unknown_object, field: object}
  - command: {kind: pickup, object: box}
  - wait: {event: object_picked, subject: box, timeout: 300}
  - expect: {state: "held_object == box and fallen == false"}
  - command: {kind: release}
  - wait: {event: object_released, subject: box, timeout: 300}
  - expect: {state: "fallen == false"}
