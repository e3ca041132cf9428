// A small client of the Foxglove WebSocket protocol (subprotocol foxglove.sdk.v1, which foxglove-sdk serves): text
// frames are JSON (serverInfo, advertise, unadvertise, status); server binary frames with opcode
// 1 carry a message (uint32 subscription id, uint64 log time in ns, payload); client binary
// frames with opcode 1 publish (uint32 client channel id, payload). Little endian throughout.
"use strict";

class FoxgloveClient {
  constructor(url, topics, onMessage, onLink) {
    this.url = url; this.topics = topics; this.onMessage = onMessage; this.onLink = onLink;
    this.subs = new Map();         // subscription id -> topic
    this.clientChannels = new Map(); // topic -> client channel id
    this.pendingAdvertise = [];
    this.canPublish = false;
    this.connect();
  }

  connect() {
    const ws = new WebSocket(this.url, ["foxglove.sdk.v1", "foxglove.websocket.v1"]);
    ws.binaryType = "arraybuffer";
    this.ws = ws;
    ws.onopen = () => this.onLink("open");
    ws.onclose = () => {
      this.onLink("closed"); this.canPublish = false; this.subs.clear(); this.clientChannels.clear();
      setTimeout(() => this.connect(), 1000);
    };
    ws.onmessage = (ev) => {
      if (typeof ev.data === "string") { this.onText(JSON.parse(ev.data)); return; }
      const dv = new DataView(ev.data);
      if (dv.getUint8(0) !== 1) return;
      const topic = this.subs.get(dv.getUint32(1, true));
      if (topic !== undefined) this.onMessage(topic, new Uint8Array(ev.data, 13));
    };
  }

  onText(m) {
    if (m.op === "serverInfo") {
      this.canPublish = (m.capabilities || []).includes("clientPublish");
      for (const [topic, schemaName] of this.pendingAdvertise) this.advertise(topic, schemaName);
    } else if (m.op === "advertise") {
      const subscriptions = [];
      for (const ch of m.channels) {
        if (this.topics.includes(ch.topic) && ![...this.subs.values()].includes(ch.topic)) {
          const id = this.subs.size + 1;
          this.subs.set(id, ch.topic);
          subscriptions.push({ id, channelId: ch.id });
        }
      }
      if (subscriptions.length) this.ws.send(JSON.stringify({ op: "subscribe", subscriptions }));
    }
  }

  advertise(topic, schemaName) {
    if (!this.pendingAdvertise.some(([t]) => t === topic)) this.pendingAdvertise.push([topic, schemaName]);
    if (!this.canPublish || this.clientChannels.has(topic)) return;
    const id = this.clientChannels.size + 1;
    this.clientChannels.set(topic, id);
    this.ws.send(JSON.stringify({ op: "advertise", channels: [{ id, topic, encoding: "json", schemaName }] }));
  }

  publishJson(topic, obj) {
    const id = this.clientChannels.get(topic);
    if (id === undefined || this.ws.readyState !== WebSocket.OPEN) return false;
    const payload = new TextEncoder().encode(JSON.stringify(obj));
    const buf = new Uint8Array(5 + payload.length);
    buf[0] = 1;
    new DataView(buf.buffer).setUint32(1, id, true);
    buf.set(payload, 5);
    this.ws.send(buf);
    return true;
  }
}
