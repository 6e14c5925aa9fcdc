"""One emulated X-series servo: its control table and its motion over time.

The present position moves toward the goal at the profile velocity (or the velocity limit
when the profile is 0) while torque is on; goals outside the position limits are refused
with a data limit error; EEPROM writes with torque on are refused with an access error. An
obstacle (`place_obstacle`) stops the motion there (a finger meeting a book): in current-based
position mode the present current then rises to the goal current. An overload sets the
hardware error status and the alert bit, and drops torque until a reboot.
"""

from __future__ import annotations

from bookbot_bt.drivers.dynamixel import control_table as ct
from bookbot_bt.drivers.dynamixel.packet import ALERT_BIT, from_le, le

#: Error numbers of the status packet.
ERR_DATA_LIMIT = 0x06
ERR_ACCESS = 0x07
ERR_DATA_LENGTH = 0x05
#: Velocity limit (address 44) at power-up, in 0.229 rpm units: about 4.8 rad/s.
DEFAULT_VELOCITY_LIMIT = 200
#: Present current while moving freely, in 2.69 mA units.
FREE_CURRENT = 20


class XServo:
    """The state of one X-series servo, advanced lazily to the time of each request."""

    def __init__(
        self,
        device_id: int,
        *,
        model: int = 1020,
        firmware: int = 46,
        position_ticks: int = 2048,
        now_s: float = 0.0,
    ) -> None:
        self.table = bytearray(ct.TABLE_SIZE)
        self._put(ct.MODEL_NUMBER, model)
        self._put(ct.FIRMWARE_VERSION, firmware)
        self._put(ct.ID, device_id)
        self._put(ct.OPERATING_MODE, ct.MODE_POSITION)
        self._put(ct.CURRENT_LIMIT, 1193)
        self.table[44:48] = le(DEFAULT_VELOCITY_LIMIT, 4)
        self._put(ct.MAX_POSITION_LIMIT, 4095)
        self._put(ct.MIN_POSITION_LIMIT, 0)
        self._put(ct.GOAL_POSITION, position_ticks)
        self._put(ct.GOAL_CURRENT, 1193)
        self.position = float(position_ticks)
        self.velocity_ticks_s = 0.0
        self._obstacle: tuple[int, int] | None = None
        self._time_s = now_s
        self._publish(0)

    @property
    def device_id(self) -> int:
        return self.table[ct.ID.address]

    def get(self, item: ct.Item) -> int:
        """The value of a control-table item."""
        raw = bytes(self.table[item.address : item.address + item.size])
        return from_le(raw, signed=item.signed)

    def _put(self, item: ct.Item, value: int) -> None:
        self.table[item.address : item.address + item.size] = le(value, item.size)

    @property
    def torque(self) -> bool:
        return bool(self.table[ct.TORQUE_ENABLE.address])

    @property
    def error_byte(self) -> int:
        """The alert bit of a status packet (set while a hardware error stands)."""
        return ALERT_BIT if self.get(ct.HARDWARE_ERROR_STATUS) else 0

    def overload(self) -> None:
        """Trip the overload error: alert bit, torque off, motion stops."""
        self._put(ct.HARDWARE_ERROR_STATUS, self.get(ct.HARDWARE_ERROR_STATUS) | 0x20)
        self._put(ct.TORQUE_ENABLE, 0)

    def place_obstacle(self, ticks: int | None) -> None:
        """Block motion past ``ticks`` from the side the servo is on now (None: remove)."""
        if ticks is None:
            self._obstacle = None
            return
        side = 1 if self.position >= ticks else -1
        self._obstacle = (ticks, side)

    def reboot(self) -> None:
        """What a reboot does: the error clears, torque comes up off, goal = present."""
        self._put(ct.HARDWARE_ERROR_STATUS, 0)
        self._put(ct.TORQUE_ENABLE, 0)
        self._put(ct.GOAL_POSITION, round(self.position))

    def advance(self, now_s: float) -> None:
        """Move toward the goal for the time since the last request."""
        dt = now_s - self._time_s
        if dt <= 0.0:
            return
        self._time_s = now_s
        if not self.torque:
            self.velocity_ticks_s = 0.0
            self._publish(0)
            return
        goal = float(self.get(ct.GOAL_POSITION))
        profile = self.get(ct.PROFILE_VELOCITY) or from_le(bytes(self.table[44:48]))
        speed = profile * ct.VELOCITY_UNIT_RPM / 60.0 * ct.TICKS_PER_TURN
        target = self.position + max(-speed * dt, min(speed * dt, goal - self.position))
        current = FREE_CURRENT if target != self.position else 0
        if self._obstacle is not None:
            ticks, side = self._obstacle
            if (target - ticks) * side <= 0 and (goal - ticks) * side < 0:
                target = float(ticks)
                current = self._stall_current()
        self.velocity_ticks_s = (target - self.position) / dt
        self.position = target
        self._publish(current)

    def _stall_current(self) -> int:
        limit = self.get(ct.CURRENT_LIMIT)
        if self.get(ct.OPERATING_MODE) == ct.MODE_CURRENT_BASED_POSITION:
            return min(abs(self.get(ct.GOAL_CURRENT)), limit)
        return limit

    def _publish(self, current: int) -> None:
        self._put(ct.PRESENT_POSITION, round(self.position))
        rpm = self.velocity_ticks_s / ct.TICKS_PER_TURN * 60.0
        self._put(ct.PRESENT_VELOCITY, round(rpm / ct.VELOCITY_UNIT_RPM))
        self._put(ct.PRESENT_CURRENT, current)
        self._put(ct.MOVING, int(self.velocity_ticks_s != 0.0))

    def read(self, address: int, length: int) -> tuple[int, bytes]:
        """Error number and bytes of a read."""
        if address + length > ct.TABLE_SIZE or length == 0:
            return ERR_DATA_LENGTH, b""
        return 0, bytes(self.table[address : address + length])

    def write(self, address: int, data: bytes) -> int:
        """Apply a write; returns the error number (0 when accepted)."""
        end = address + len(data)
        if end > ct.TABLE_SIZE or not data:
            return ERR_DATA_LENGTH
        if address < ct.RAM_START and self.torque:
            return ERR_ACCESS
        if address <= ct.HARDWARE_ERROR_STATUS.address < end or address >= 122:
            return ERR_ACCESS  # read-only items
        if address == ct.GOAL_POSITION.address and len(data) == 4:
            goal = from_le(data, signed=True)
            low, high = self.get(ct.MIN_POSITION_LIMIT), self.get(ct.MAX_POSITION_LIMIT)
            if not low <= goal <= high:
                return ERR_DATA_LIMIT
        if address == ct.TORQUE_ENABLE.address and data[0] and self.get(ct.HARDWARE_ERROR_STATUS):
            return ERR_ACCESS  # torque stays off until a reboot
        self.table[address:end] = data
        return 0
