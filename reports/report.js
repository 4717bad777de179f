// The plots of report.html. Every <canvas data-chart="ID"> is drawn by Chart.js from the spec
// of that ID in the page's data (<script type="application/json" id="report-data">), which
// reports/html_report.cc writes: axes (label, log or linear, range), series (lines, points,
// bands between two curves) and marks (vertical stripes and lines). Text reaches the page only
// through textContent and the canvas, never as markup. A plot that cannot be drawn says so in
// its place and in the banner at the top, so a broken page never looks complete.
(function () {
  'use strict';

  const problems = [];
  const banner = document.getElementById('plot-status');

  function say(text) {
    problems.push(text);
    banner.textContent = 'Not every plot could be drawn: ' + problems.join('; ') +
        '. Read the tables; do not sign a report whose plots are missing.';
    banner.hidden = false;
  }

  let data = {charts: {}};
  try {
    data = JSON.parse(document.getElementById('report-data').textContent);
  } catch (e) {
    say('the page\'s data cannot be read (' + e.message + ')');
  }

  // 10⁻⁸ style labels for the powers of ten of a log axis; 2 and 5 as well on a short one.
  const SUPERSCRIPT = {'-': '\u207b', '0': '\u2070', '1': '\u00b9', '2': '\u00b2', '3': '\u00b3',
    '4': '\u2074', '5': '\u2075', '6': '\u2076', '7': '\u2077', '8': '\u2078', '9': '\u2079'};
  function powerOfTen(e) {
    if (e === 0) return '1';
    if (e === 1) return '10';
    return '10' + String(e).split('').map((c) => SUPERSCRIPT[c]).join('');
  }
  function logTick(value, index, ticks) {
    const decades = Math.log10(ticks[ticks.length - 1].value / ticks[0].value);
    const e = Math.floor(Math.log10(value) + 1e-9);
    const m = Math.round(value / Math.pow(10, e) * 1e6) / 1e6;
    if (m !== 1 && !(decades < 2.5 && (m === 2 || m === 5))) return '';
    if (e >= -3 && e <= 4) return String(Number(value.toPrecision(3)));
    return (m === 1 ? '' : m + '\u00d7') + powerOfTen(e);
  }
  // Grid lines of a log axis: darker at the labelled ticks; on a long axis only those.
  function logGrid(context) {
    if (context.tick && context.tick.label) return '#c4c4c4';
    const s = context.scale;
    return s && Math.log10(s.max / s.min) > 4 ? 'rgba(0,0,0,0)' : '#ececec';
  }
  function linearTick(value) {
    return Number(value.toPrecision(6)).toString();
  }

  // Vertical stripes (masked bins, stretches over a limit, gaps) and vertical lines (a
  // permissible speed, the worst window), drawn under and over the data.
  const marks = {
    id: 'trackrideMarks',
    beforeDatasetsDraw(chart, args, options) {
      const x = chart.scales.x;
      const area = chart.chartArea;
      const ctx = chart.ctx;
      ctx.save();
      for (const s of options.stripes || []) {
        const a = Math.max(x.getPixelForValue(s.from), area.left);
        const b = Math.min(x.getPixelForValue(s.to), area.right);
        if (!(b >= a) || !isFinite(a) || !isFinite(b)) continue;
        ctx.fillStyle = s.color;
        ctx.fillRect(a, area.top, Math.max(b - a, 3), area.bottom - area.top);  // a short stretch stays visible
      }
      ctx.restore();
    },
    afterDatasetsDraw(chart, args, options) {
      const x = chart.scales.x;
      const area = chart.chartArea;
      const ctx = chart.ctx;
      ctx.save();
      for (const l of options.lines || []) {
        const p = x.getPixelForValue(l.at);
        if (!isFinite(p) || p < area.left || p > area.right) continue;
        ctx.strokeStyle = l.color;
        ctx.lineWidth = 1.5;
        ctx.setLineDash(l.dash || []);
        ctx.beginPath();
        ctx.moveTo(p, area.top);
        ctx.lineTo(p, area.bottom);
        ctx.stroke();
        if (l.label) {
          ctx.setLineDash([]);
          ctx.fillStyle = l.color;
          ctx.font = '10px ' + Chart.defaults.font.family;
          ctx.textAlign = p > (area.left + area.right) / 2 ? 'right' : 'left';
          ctx.fillText(l.label, p + (ctx.textAlign === 'left' ? 3 : -3), area.top + 11);
        }
      }
      ctx.restore();
    },
  };

  function points(list) {
    return list.map((p) => ({x: p[0], y: p[1]}));
  }

  function axis(spec, position) {
    const a = {
      type: spec.log ? 'logarithmic' : 'linear',
      position: position,
      title: {display: true, text: spec.label},
      ticks: {callback: spec.log ? logTick : linearTick, autoSkip: !spec.log, maxRotation: 0},
    };
    if (spec.log) a.grid = {color: logGrid};
    if (spec.min !== undefined && spec.min !== null) a.min = spec.min;
    if (spec.max !== undefined && spec.max !== null) a.max = spec.max;
    if (!spec.log && spec.min === undefined) a.beginAtZero = false;
    return a;
  }

  function datasets(spec) {
    const out = [];
    for (const s of spec.series) {
      const common = {
        label: s.label,
        legendHidden: s.label === '',
        borderColor: s.color,
        backgroundColor: s.color,
        borderWidth: s.width === undefined ? 1.5 : s.width,
        borderDash: s.dash || [],
        pointRadius: 0,
        pointHitRadius: 4,
        spanGaps: false,
        tension: 0,
      };
      if (s.kind === 'band') {
        out.push(Object.assign({}, common, {
          data: points(s.upper), fill: '+1', backgroundColor: s.fill, borderWidth: s.width || 0,
        }));
        out.push(Object.assign({}, common, {
          label: '', data: points(s.lower), fill: false, borderWidth: s.width || 0, legendHidden: true,
        }));
      } else if (s.kind === 'points') {
        out.push(Object.assign({}, common, {
          data: points(s.data), showLine: false, pointRadius: s.radius || 2.5,
          pointStyle: s.marker || 'circle', borderWidth: 1.2,
          backgroundColor: s.hollow ? 'rgba(0,0,0,0)' : s.color,
        }));
      } else if (s.kind === 'legend') {
        // A legend entry for a kind of stripe or line drawn by the marks plugin.
        out.push(Object.assign({}, common, {data: [], backgroundColor: s.fill || s.color}));
      } else {
        // A line, with its points marked where the spec asks (a value per band).
        out.push(Object.assign({}, common, {data: points(s.data), fill: false, pointRadius: s.points || 0}));
      }
    }
    return out;
  }

  function draw(canvas, spec) {
    if (!spec) throw new Error('no data for this plot');
    const sets = datasets(spec);
    if (!sets.some((d) => d.data.length > 0)) throw new Error('nothing to plot');
    const scales = {x: axis(spec.x, 'bottom'), y: axis(spec.y, 'left')};
    if (spec.x.top) {
      // A second scale of the same axis in other units (km/h over mph).
      scales.xTop = {
        type: 'linear', position: 'top', grid: {drawOnChartArea: false},
        title: {display: true, text: spec.x.top.label},
        min: spec.x.min * spec.x.top.factor, max: spec.x.max * spec.x.top.factor,
        ticks: {callback: linearTick, includeBounds: false},
      };
    }
    return new Chart(canvas, {
      type: 'line',
      data: {datasets: sets},
      options: {
        animation: false,
        responsive: true,
        maintainAspectRatio: false,
        devicePixelRatio: 2,
        normalized: true,
        interaction: {mode: 'nearest', intersect: false},
        scales: scales,
        plugins: {
          legend: {
            position: 'bottom',
            labels: {boxWidth: 18, boxHeight: 5, font: {size: 10},
              filter: (item, chartData) => !chartData.datasets[item.datasetIndex].legendHidden},
          },
          tooltip: {enabled: true},
          trackrideMarks: {stripes: spec.stripes || [], lines: spec.lines || []},
        },
      },
      plugins: [marks],
    });
  }

  if (typeof Chart === 'undefined') {
    say('the charting library is missing from the page');
  } else {
    Chart.defaults.font.family = getComputedStyle(document.body).fontFamily;
    Chart.defaults.font.size = 11;
    Chart.defaults.color = '#222';
  }
  let drawn = 0;
  const canvases = document.querySelectorAll('canvas[data-chart]');
  for (const canvas of canvases) {
    try {
      if (typeof Chart === 'undefined') throw new Error('no charting library');
      draw(canvas, data.charts[canvas.dataset.chart]);
      drawn++;
    } catch (e) {
      const note = document.createElement('p');
      note.className = 'plot-failed';
      note.textContent = 'This plot could not be drawn: ' + e.message + '.';
      canvas.parentNode.replaceWith(note);
      say(canvas.getAttribute('aria-label') + ' (' + e.message + ')');
    }
  }
  document.body.dataset.plots = String(canvases.length);
  document.body.dataset.plotsDrawn = String(drawn);

  // A printed page lays the plots out again at the paper's width.
  window.addEventListener('beforeprint', () => {
    if (typeof Chart === 'undefined') return;
    for (const id in Chart.instances) Chart.instances[id].resize();
  });
})();
