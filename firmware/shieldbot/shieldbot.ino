// acotc Mode II firmware: BOE Shield-Bot (Arduino Uno) with a serial Bluetooth module
// (HC-05/eb500 style SPP on Serial, or an HM-10 BLE module: FFE0/FFE1) at 9600 baud.
// Implements the robot side of docs/PROTOCOL.md, version 2 (SIDE), falling back to version 1
// when a host refuses HELLO,2 with ERR,3; src/robot/sim.rs is the executable specification.
// Servos: left pin 13, right pin 12 (1500 us stop, 1700/1300 full).
// Whiskers on pins 7 (left) and 5 (right), active low.
// Side sensors (SIDE, version 2): a Parallax PING))) on each side, on brackets turned to face
// sideways: left (heading - 90 deg) on pin 8, right (heading + 90 deg) on pin 4; 3 cm - 3 m,
// the face about 5 cm from the centre. Sent every SIDE_MS while driving, besides the POSE polls.
// Tags "KW:<keyword>" mark every protocol keyword (tests/robot_firmware.rs).
#include <Servo.h>

const int VERSION = 2;                // highest version spoken (SIDE from 2 on)
const unsigned long POLL_MS = 250, REPLY_TIMEOUT_MS = 200, HEARTBEAT_TIMEOUT_MS = 1500;
const unsigned long SIDE_MS = 500;
const int PING_LEFT = 8, PING_RIGHT = 4;
const long SIDE_OFFSET_CM = 5, PING_MAX_CM = 300;
const float TOP_SPEED = 23.0, TRACK = 10.75, TICK = 0.02;

Servo left, right;
uint8_t seq = 0;
char state = 'I';
bool welcomed = false, go = false;
bool sideOn = true;                   // before WELCOME: say HELLO,2; after: send SIDE
unsigned long lastSide = 0;
int route = -1, count = 0, nextIx = 0;
int wpIx[2];
float wpX[2], wpY[2];
int held = 0;
float x = 0, y = 0, th = 0;           // odometry, cm and radians
String pendingEvent = "";             // a REACHED / OBST / DONE waiting to be sent
unsigned long lastReply = 0, lastTick = 0;

uint8_t xorOf(const String &s) {
  uint8_t c = 0;
  for (unsigned i = 0; i < s.length(); i++) c ^= (uint8_t)s[i];
  return c;
}

void sendLine(const String &body) {
  char ck[3];
  sprintf(ck, "%02X", xorOf(body));
  Serial.print("$"); Serial.print(body); Serial.print("*"); Serial.print(ck); Serial.print("\r\n");
}

// Reads one line ("$...*HH") within the timeout; returns the body or "" on timeout / bad line.
String readReply(unsigned long timeoutMs) {
  unsigned long t0 = millis();
  String line = "";
  bool in = false;
  while (millis() - t0 < timeoutMs) {
    if (!Serial.available()) { continue; }
    char ch = Serial.read();
    if (ch == '$') { line = ""; in = true; continue; }
    if (!in) continue;
    if (ch == '\n' || ch == '\r') {
      int star = line.lastIndexOf('*');
      if (star < 0) return "";
      String body = line.substring(0, star);
      uint8_t ck = (uint8_t)strtol(line.substring(star + 1).c_str(), NULL, 16);
      return ck == xorOf(body) ? body : "";
    }
    if (line.length() < 64) line += ch; else return "";
  }
  return "";
}

String field(const String &s, int i) {          // i-th comma-separated field
  int from = 0;
  for (int k = 0; k < i; k++) { from = s.indexOf(',', from) + 1; if (from == 0) return ""; }
  int to = s.indexOf(',', from);
  return to < 0 ? s.substring(from) : s.substring(from, to);
}

// PING))) on `pin`: cm from the robot's centre, or -1 when nothing is within its range.
long pingCm(int pin) {
  pinMode(pin, OUTPUT); digitalWrite(pin, LOW); delayMicroseconds(2);
  digitalWrite(pin, HIGH); delayMicroseconds(5); digitalWrite(pin, LOW);
  pinMode(pin, INPUT);
  unsigned long us = pulseIn(pin, HIGH, 20000UL);   // 0: no echo within 20 ms
  long cm = us / 29 / 2;
  return (us == 0 || cm > PING_MAX_CM) ? -1 : cm + SIDE_OFFSET_CM;
}

void apply(const String &kw, long a, long b, long c, long d) {
  if (kw == "WELCOME") {                                                   // KW:WELCOME
    welcomed = a >= 1 && a <= (sideOn ? VERSION : 1);                      // its own version or older
    if (welcomed && a < 2) sideOn = false;
  }
  else if (kw == "OK") {}                                                  // KW:OK
  else if (kw == "ROUTE") { route = a; count = b; nextIx = 0; held = 0; go = false; state = 'I'; }  // KW:ROUTE
  else if (kw == "WP") {                                                   // KW:WP
    if (a == route && b == nextIx && held < 2) { wpIx[held] = b; wpX[held] = c; wpY[held] = d; held++; nextIx++; }
  }
  else if (kw == "GO") { if (a == route) { go = true; state = 'F'; } }    // KW:GO
  else if (kw == "STOP") { go = false; held = 0; count = 0; route = -1; state = 'I'; }  // KW:STOP
  else if (kw == "SETPOSE") { x = a; y = b; th = c * PI / 180.0; }        // KW:SETPOSE
  else if (kw == "ERR") { if (!welcomed && a == 3) sideOn = false; }      // KW:ERR (3: an old host, say HELLO,1)
}

String nextRequest() {
  String s = String(seq) + ",";
  if (!welcomed) return s + "HELLO," + (sideOn ? VERSION : 1) + ",SHIELDBOT";   // KW:HELLO
  if (pendingEvent.length()) { String e = pendingEvent; pendingEvent = ""; return s + e; }
  if (route >= 0 && held < 2 && nextIx < count) return s + "NEXT," + route + "," + nextIx;   // KW:NEXT
  int deg = ((int)lround(th * 180.0 / PI) % 360 + 360) % 360;
  if (sideOn && go && state == 'F' && millis() - lastSide >= SIDE_MS) {
    lastSide = millis();
    return s + "SIDE," + (long)lround(x) + "," + (long)lround(y) + "," + deg + "," + pingCm(PING_LEFT) + "," + pingCm(PING_RIGHT);   // KW:SIDE
  }
  return s + "POSE," + (long)lround(x) + "," + (long)lround(y) + "," + deg + "," + state;   // KW:POSE
}

void drive(float vl, float vr) {
  left.writeMicroseconds(1500 + (int)(200 * vl / TOP_SPEED));
  right.writeMicroseconds(1500 - (int)(200 * vr / TOP_SPEED));
  float v = (vl + vr) / 2, w = (vr - vl) / TRACK;
  x += v * cos(th) * TICK; y += v * sin(th) * TICK; th += w * TICK;
}

void control() {
  if (state != 'F' || !go || held == 0) { drive(0, 0); return; }
  if (digitalRead(7) == LOW || digitalRead(5) == LOW) {                    // whisker contact
    drive(0, 0); go = false; state = 'W';
    pendingEvent = String("OBST,") + (long)lround(x + 6 * cos(th)) + "," + (long)lround(y + 6 * sin(th));  // KW:OBST
    return;
  }
  float dx = wpX[0] - x, dy = wpY[0] - y, dist = sqrt(dx * dx + dy * dy);
  if (dist <= 1.0) {
    pendingEvent = String("REACHED,") + route + "," + wpIx[0] + "," + (long)lround(x) + "," + (long)lround(y);  // KW:REACHED
    bool last = wpIx[0] + 1 >= count;
    wpIx[0] = wpIx[1]; wpX[0] = wpX[1]; wpY[0] = wpY[1]; held--;
    if (last) { go = false; state = 'I'; pendingEvent += ""; }
    return;
  }
  float err = atan2(dy, dx) - th;
  while (err > PI) err -= 2 * PI;
  while (err < -PI) err += 2 * PI;
  if (fabs(err) > 8 * PI / 180) { float s = err > 0 ? TOP_SPEED / 2 : -TOP_SPEED / 2; drive(-s, s); }
  else { float v = min(TOP_SPEED, 2 * dist + 2), w = 6 * err; drive(v - w * TRACK / 2, v + w * TRACK / 2); }
}

void setup() {
  Serial.begin(9600);
  left.attach(13); right.attach(12);
  pinMode(7, INPUT); pinMode(5, INPUT);
}

void loop() {
  // Request, then wait for its reply; repeat the same request (same seq) on a timeout.
  String req = nextRequest();
  String body = "";
  for (int tries = 0; body == "" ; tries++) {
    sendLine(req);
    body = readReply(REPLY_TIMEOUT_MS);
    if (body != "" && field(body, 0).toInt() != seq) body = "";   // a stale reply
    if (millis() - lastReply > HEARTBEAT_TIMEOUT_MS && state == 'F') { go = false; state = 'H'; drive(0, 0); }
    if (body == "") control();
  }
  lastReply = millis();
  seq++;
  apply(field(body, 1), field(body, 2).toInt(), field(body, 3).toInt(), field(body, 4).toInt(), field(body, 5).toInt());
  if (state == 'I' && route >= 0 && pendingEvent.startsWith("REACHED") && nextIx >= count && held == 0) {
    pendingEvent += "";  // DONE follows the last REACHED
  }
  if (!go && held == 0 && nextIx >= count && count > 0 && route >= 0 && state == 'I' && pendingEvent == "") {
    pendingEvent = String("DONE,") + route;                                // KW:DONE
    route = -1;
  }
  unsigned long t0 = millis();
  while (millis() - t0 < 20) {}
  control();
}
