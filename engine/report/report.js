// The interactive part of a mathchan report: builds the page from the embedded JSON, draws one
// uPlot chart per unit with linked cursors and zoom, and recomputes the Measure table for the
// window the user selects. No network access.
(function () {
  'use strict';

  var data = JSON.parse(document.getElementById('mathchan-data').textContent);
  var root = document.getElementById('report');
  var palette = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#17becf'];
  var measureColumns = [
    ['start', 'start'], ['end', 'end'], ['difference', 'difference'], ['maximum', 'max'],
    ['minimum', 'min'], ['average', 'average'], ['sigma', '\u03c3'], ['count', 'count'],
    ['duration', 'duration [s]']
  ];

  function el(tag, attrs) {
    var node = document.createElement(tag);
    if (attrs) {
      Object.keys(attrs).forEach(function (k) {
        if (k === 'text') node.textContent = attrs[k];
        else if (k === 'className') node.className = attrs[k];
        else node.setAttribute(k, attrs[k]);
      });
    }
    for (var i = 2; i < arguments.length; i++) {
      if (arguments[i] !== null && arguments[i] !== undefined) node.appendChild(arguments[i]);
    }
    return node;
  }

  function formatNumber(v) {
    if (v === null || v === undefined || !isFinite(v)) return '\u2013';
    var a = Math.abs(v);
    if (a !== 0 && (a >= 1e7 || a < 1e-4)) return v.toExponential(4);
    return String(Number(v.toPrecision(7)));
  }

  function keyValueTable(rows, className) {
    var table = el('table', {className: className || 'kv'});
    rows.forEach(function (r) {
      table.appendChild(el('tr', null, el('th', {text: r[0]}), el('td', {text: r[1]})));
    });
    return table;
  }

  // Index of the first sample with time >= t.
  function lowerBound(times, t) {
    var lo = 0, hi = times.length;
    while (lo < hi) {
      var mid = (lo + hi) >> 1;
      if (times[mid] < t) lo = mid + 1; else hi = mid;
    }
    return lo;
  }

  // The Measure statistics of one channel over [from, to], from its finite samples; the same
  // definitions as the engine's window statistics.
  function measure(times, values, from, to) {
    var first = null, last = null, tFirst = 0, tLast = 0, count = 0, sum = 0;
    var max = -Infinity, min = Infinity;
    var begin = lowerBound(times, from), i;
    for (i = begin; i < times.length && times[i] <= to; i++) {
      var y = values[i];
      if (y === null || !isFinite(y)) continue;
      if (first === null) { first = y; tFirst = times[i]; }
      last = y; tLast = times[i];
      count++; sum += y;
      if (y > max) max = y;
      if (y < min) min = y;
    }
    if (count === 0) {
      return {start: null, end: null, difference: null, maximum: null, minimum: null,
              average: null, sigma: null, count: 0, duration: null};
    }
    var mean = sum / count, squares = 0;
    for (i = begin; i < times.length && times[i] <= to; i++) {
      var v = values[i];
      if (v === null || !isFinite(v)) continue;
      squares += (v - mean) * (v - mean);
    }
    return {start: first, end: last, difference: last - first, maximum: max, minimum: min,
            average: mean, sigma: Math.sqrt(squares / count), count: count,
            duration: tLast - tFirst};
  }

  function measureTable(rows) {
    var head = el('tr', null, el('th', {text: 'channel'}), el('th', {text: 'unit'}));
    measureColumns.forEach(function (c) { head.appendChild(el('th', {text: c[1]})); });
    var table = el('table', {className: 'measure'}, el('thead', null, head));
    var body = el('tbody');
    rows.forEach(function (r) {
      var tr = el('tr', {'data-channel': r.channel}, el('th', {text: r.channel}),
                  el('td', {text: r.unit}));
      measureColumns.forEach(function (c) {
        var v = r[c[0]];
        var td = el('td', {text: c[0] === 'count' ? String(v) : formatNumber(v),
                           'data-key': c[0]});
        td.setAttribute('data-value', v === null || v === undefined ? '' : String(v));
        tr.appendChild(td);
      });
      body.appendChild(tr);
    });
    table.appendChild(body);
    return table;
  }

  // Channels grouped by (time base, unit), one chart each, in order of first appearance.
  function groupsOf(log) {
    var groups = [];
    log.channels.forEach(function (c, index) {
      var g = groups.filter(function (x) { return x.time === c.time && x.unit === c.unit; })[0];
      if (!g) { g = {time: c.time, unit: c.unit, channels: []}; groups.push(g); }
      g.channels.push(index);
    });
    return groups;
  }

  function buildLog(log, logIndex) {
    var section = el('section', {className: 'log', id: 'log-' + logIndex});
    var heading = el('h2', {text: log.name});
    if (log.verdict) {
      heading.appendChild(el('span', {className: 'verdict ' + log.verdict.toLowerCase(),
                                      text: log.verdict}));
    }
    section.appendChild(heading);

    var facts = el('div', {className: 'facts'});
    facts.appendChild(el('div', null, el('h3', {text: 'File'}), keyValueTable(log.metadata)));
    facts.appendChild(el('div', null, el('h3', {text: 'GPS quality'}), keyValueTable(log.gps)));
    section.appendChild(facts);
    if (log.warnings.length) {
      var list = el('ul', {className: 'warnings'});
      log.warnings.forEach(function (w) { list.appendChild(el('li', {text: w})); });
      section.appendChild(el('details', null, el('summary', {
        text: 'Reader warnings (' + log.warnings.length + ')'}), list));
    }

    if (log.checks.length) {
      var checks = el('table', {className: 'checks'}, el('thead', null, el('tr', null,
          el('th', {text: 'check'}), el('th', {text: 'result'}), el('th', {text: 'value'}),
          el('th', {text: 'limit'}), el('th', {text: 'detail'}))));
      var checkBody = el('tbody');
      log.checks.forEach(function (c) {
        checkBody.appendChild(el('tr', {className: c.passed ? 'pass' : 'fail'},
            el('td', {text: c.name}), el('td', {className: 'result', text: c.passed ? 'PASS' : 'FAIL'}),
            el('td', {text: c.value}), el('td', {text: c.limit}), el('td', {text: c.detail})));
      });
      checks.appendChild(checkBody);
      section.appendChild(el('h3', {text: 'Checks'}));
      section.appendChild(checks);
    }

    var state = {log: log, plots: [], syncing: false, window: log.window.slice(),
                 measureHolder: null, caption: null, source: 'engine'};
    var fromInput = el('input', {type: 'number', step: 'any', 'aria-label': 'from'});
    var toInput = el('input', {type: 'number', step: 'any', 'aria-label': 'to'});
    var toolbar = el('div', {className: 'toolbar'},
        el('label', {text: 'from '}), fromInput, el('label', {text: ' to '}), toInput,
        el('span', {text: ' s '}));
    function button(label, title, action) {
      var b = el('button', {type: 'button', title: title, text: label});
      b.addEventListener('click', action);
      toolbar.appendChild(b);
    }
    button('apply', 'Measure and zoom to this window', function () {
      setWindow(state, Number(fromInput.value), Number(toInput.value));
    });
    button('\u25c0', 'Pan left by half the window', function () { pan(state, -0.5); });
    button('\u25b6', 'Pan right by half the window', function () { pan(state, 0.5); });
    button('zoom out', 'Show twice the window', function () { zoom(state, 2.0, 0.5); });
    button('whole log', 'Show the whole log', function () {
      var r = fullRange(log);
      setWindow(state, r[0], r[1]);
    });
    toolbar.appendChild(el('span', {className: 'hint',
        text: ' drag to select a window, wheel to zoom, double-click for the whole log'}));
    state.fromInput = fromInput;
    state.toInput = toInput;
    section.appendChild(el('h3', {text: 'Plots'}));
    section.appendChild(toolbar);
    var plotsHolder = el('div', {className: 'plots'});
    section.appendChild(plotsHolder);

    section.appendChild(el('h3', {text: 'Measure'}));
    state.caption = el('p', {className: 'caption'});
    section.appendChild(state.caption);
    state.measureHolder = el('div', {className: 'measure-holder'});
    section.appendChild(state.measureHolder);
    root.appendChild(section);

    var colour = 0;
    var width = Math.max(400, plotsHolder.clientWidth || 900);
    groupsOf(log).forEach(function (g) {
      var series = [{label: 'time [s]'}];
      var columns = [log.times[g.time]];
      g.channels.forEach(function (index) {
        var c = log.channels[index];
        series.push({label: c.unit ? c.name + ' [' + c.unit + ']' : c.name,
                     stroke: palette[colour++ % palette.length], width: 1.25, spanGaps: false});
        columns.push(c.values);
      });
      var holder = el('div', {className: 'plot'});
      plotsHolder.appendChild(holder);
      var plot = new uPlot({
        width: width, height: 220,
        scales: {x: {time: false}},
        series: series,
        axes: [{label: 'time [s]'}, {label: g.unit || 'value'}],
        cursor: {sync: {key: 'mathchan-log-' + logIndex}, drag: {x: true, y: false}},
        hooks: {setScale: [function (u, key) { if (key === 'x') onScale(state, u); }]}
      }, columns, holder);
      plot.over.addEventListener('wheel', function (e) {
        e.preventDefault();
        var at = plot.posToVal(e.offsetX, 'x');
        var min = plot.scales.x.min, max = plot.scales.x.max;
        var factor = e.deltaY < 0 ? 0.8 : 1.25;
        setWindow(state, at - (at - min) * factor, at + (max - at) * factor);
      }, {passive: false});
      state.plots.push(plot);
    });
    window.addEventListener('resize', function () {
      var w = Math.max(400, plotsHolder.clientWidth);
      state.plots.forEach(function (p) { p.setSize({width: w, height: 220}); });
    });

    state.ready = true;
    if (log.measure.length) {
      showMeasure(state, log.measure, log.window[0], log.window[1], 'mathchan engine');
    } else {
      recompute(state, log.window[0], log.window[1]);
    }
    if (state.plots.length) {
      state.plots[0].setScale('x', {min: log.window[0], max: log.window[1]});
    }
    return state;
  }

  function fullRange(log) {
    var min = Infinity, max = -Infinity;
    log.times.forEach(function (t) {
      if (t.length) { min = Math.min(min, t[0]); max = Math.max(max, t[t.length - 1]); }
    });
    return isFinite(min) ? [min, max] : [0, 1];
  }

  function onScale(state, source) {
    if (state.syncing || !state.ready) return;
    var min = source.scales.x.min, max = source.scales.x.max;
    if (min === null || max === null || !isFinite(min) || !isFinite(max)) return;
    state.syncing = true;
    state.plots.forEach(function (p) {
      if (p !== source) p.setScale('x', {min: min, max: max});
    });
    state.syncing = false;
    recompute(state, min, max);
  }

  function recompute(state, from, to) {
    if (from === state.window[0] && to === state.window[1] && state.source === 'mathchan engine') {
      return;
    }
    var log = state.log;
    var rows = log.channels.map(function (c) {
      var m = measure(log.times[c.time], c.values, from, to);
      m.channel = c.name;
      m.unit = c.unit;
      return m;
    });
    showMeasure(state, rows, from, to, 'this page');
  }

  function showMeasure(state, rows, from, to, source) {
    state.window = [from, to];
    state.source = source;
    state.rows = rows;
    state.fromInput.value = String(Number(from.toPrecision(9)));
    state.toInput.value = String(Number(to.toPrecision(9)));
    state.caption.textContent = 'Window ' + formatNumber(from) + ' s to ' + formatNumber(to) +
        ' s (' + formatNumber(to - from) + ' s), computed by ' + source + '.';
    state.measureHolder.textContent = '';
    state.measureHolder.appendChild(measureTable(rows));
  }

  function setWindow(state, from, to) {
    if (!isFinite(from) || !isFinite(to) || to <= from) return;
    if (state.plots.length) {
      state.plots[0].setScale('x', {min: from, max: to});
    } else {
      recompute(state, from, to);
    }
  }

  function pan(state, fraction) {
    var w = state.window, span = w[1] - w[0];
    setWindow(state, w[0] + span * fraction, w[1] + span * fraction);
  }

  function zoom(state, factor, centre) {
    var w = state.window, span = w[1] - w[0], mid = w[0] + span * centre;
    setWindow(state, mid - span * factor / 2, mid + span * factor / 2);
  }

  function provenance() {
    var section = el('section', {className: 'provenance'}, el('h2', {text: 'Provenance'}));
    var table = el('table', {className: 'kv'}, el('thead', null, el('tr', null,
        el('th', {text: 'role'}), el('th', {text: 'file'}), el('th', {text: 'SHA-256'}))));
    data.provenance.forEach(function (p) {
      table.appendChild(el('tr', null, el('td', {text: p.role}), el('td', {text: p.path}),
                           el('td', {className: 'hash', text: p.sha256})));
    });
    section.appendChild(table);
    section.appendChild(el('p', {text: 'Made by mathchan ' + data.version + '.'}));
    return section;
  }

  document.title = data.title;
  var header = el('header', null, el('h1', {text: data.title}));
  var failed = data.logs.filter(function (l) { return l.verdict === 'FAIL'; }).length;
  var judged = data.logs.filter(function (l) { return l.verdict; }).length;
  if (judged) {
    header.appendChild(el('p', {className: 'summary ' + (failed ? 'fail' : 'pass'),
        text: (judged - failed) + ' of ' + judged + ' logs passed every check'}));
  }
  root.textContent = '';
  root.appendChild(header);
  var states = data.logs.map(buildLog);
  root.appendChild(provenance());

  window.mathchanReport = {
    logs: states.length,
    plots: function (logIndex) { return states[logIndex].plots.length; },
    setWindow: function (logIndex, from, to) { setWindow(states[logIndex], from, to); },
    window: function (logIndex) { return states[logIndex].window.slice(); },
    measure: function (logIndex) { return states[logIndex].rows; },
    source: function (logIndex) { return states[logIndex].source; }
  };
})();
