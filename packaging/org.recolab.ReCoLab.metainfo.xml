<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: GPL-3.0-or-later -->
<!-- AppStream metadata, installed as /usr/share/metainfo/org.recolab.ReCoLab.metainfo.xml. -->
<component type="desktop-application">
  <id>org.recolab.ReCoLab</id>
  <metadata_license>FSFAP</metadata_license>
  <project_license>GPL-3.0-or-later</project_license>
  <name>ReCoLab</name>
  <summary>Co-evolve the bodies and brains of modular robots</summary>
  <developer_name>ReCoLab developers</developer_name>
  <update_contact>recolab-dev@lists.recolab.org</update_contact>
  <description>
    <p>
      ReCoLab is a workbench for evolutionary robotics. It co-evolves the body and the neural controller of
      RoboGen-style modular robots (bricks, hinges, servos, sensors) in a deterministic rigid-body simulation
      that builds a RoboGen robot file into the same robot as RoboGen does, optionally letting every robot learn
      during its lifetime with reinforcement learning (ReCoAl) before it is judged.
    </p>
    <p>Features:</p>
    <ul>
      <li>An arena editor with obstacles, goals, lights and live A* routes</li>
      <li>Runs that can be paused, stopped and resumed with identical results</li>
      <li>Live fitness and reward plots, the population, the genealogy and a 3D replay of any robot</li>
      <li>Export of 3D-printable parts, an Arduino sketch and a bill of materials</li>
      <li>A command line (recolab-cli) for everything the workbench does, and MPI for clusters</li>
    </ul>
  </description>
  <launchable type="desktop-id">recolab.desktop</launchable>
  <categories>
    <category>Science</category>
    <category>Education</category>
    <category>Robotics</category>
  </categories>
  <keywords>
    <keyword>robot</keyword>
    <keyword>evolution</keyword>
    <keyword>RoboGen</keyword>
    <keyword>simulation</keyword>
  </keywords>
  <provides>
    <binary>recolab</binary>
    <binary>recolab-cli</binary>
    <mediatype>application/x-recolab-run</mediatype>
    <mediatype>application/x-recolab-experiment</mediatype>
  </provides>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.10.2" date="2026-12-25">
      <description>
        <p>The same physics (revision 11). Several study processes can share one study directory, each
          leaving a run that another is writing to it.</p>
      </description>
    </release>
    <release version="0.10.1" date="2026-12-25">
      <description>
        <p>The same physics (revision 11, bit for bit) in about 8 % fewer operations a step: faster collision
          between a robot's own parts and a cheaper articulated solve. Study files check their budget against
          the experiment's ranges.</p>
      </description>
    </release>
    <release version="0.10.0" date="2026-12-25">
      <description>
        <p>Physics revision 11: the recolab engine solves the same contact and servo problem in about an eighth
          fewer operations a step; its robots move as RoboGen's as before, and runs stored with earlier
          revisions resume on their own physics.</p>
      </description>
    </release>
    <release version="0.9.3" date="2026-12-25">
      <description>
        <p>Every range check names the range and the value given in the same words, from one table per
          configuration; the physics is unchanged.</p>
      </description>
    </release>
    <release version="0.9.2" date="2026-12-25">
      <description>
        <p>Every robot RoboGen reproduces itself is within 25 % of RoboGen's distance on both engines, over a
          reference set of 95 robots; the arena editor keeps an arena's numbers as its file has them. The
          physics is unchanged.</p>
      </description>
    </release>
    <release version="0.9.1" date="2026-12-24">
      <description>
        <p>Errors list a setting's choices as files write them; the static analysis covers the workbench's
          code too and runs in a quarter of the time. The physics is unchanged.</p>
      </description>
    </release>
    <release version="0.9.0" date="2026-12-24">
      <description>
        <p>ReCoLab's own physics engine is called recolab (files that say robot are still read); every
          RoboGen part is printable, the rotator included; the bill of materials lists position and
          continuous-rotation servos apart.</p>
      </description>
    </release>
    <release version="0.8.1" date="2026-12-24">
      <description>
        <p>A study keeps the physics revision it was begun with, so a later ReCoLab continues it on the
          same physics; RoboGen's rule for what an IR sensor reads of several hits (an option); RoboGen's
          wheel and wheg designs for printing; the largest sources split by concept.</p>
      </description>
    </release>
    <release version="0.8.0" date="2026-12-24">
      <description>
        <p>Physics revision 10: the Bullet reference engine solves every step exactly, as ODE solves
          RoboGen's, so 25 of RoboGen's 32 moving robots (20 of the 21 RoboGen reproduces itself) move within
          25 % of RoboGen's distance on it, and RoboGen's wheels, whegs and rotators follow RoboGen's motor
          angles to a fraction of a degree.</p>
      </description>
    </release>
    <release version="0.7.0" date="2026-12-24">
      <description>
        <p>Physics revision 9: a RoboGen robot's parts are placed where RoboGen's own single-precision build
          puts them, so symmetric robots break their symmetry as in RoboGen and 20 of the 21 robots RoboGen
          reproduces itself move within 25 % of RoboGen's distance; faster builds of the test suite.</p>
      </description>
    </release>
    <release version="0.6.1" date="2026-12-24">
      <description>
        <p>The A* fitness's final distance as the closest approach along the route; chapter 3 and the
          thesis-choices studies at physics revision 8; every speed target measured again.</p>
      </description>
    </release>
    <release version="0.6.0" date="2026-12-24">
      <description>
        <p>Physics revision 8: the recolab engine bounds friction as RoboGen's ODE does, so RoboGen's robots
          rank and travel closer to RoboGen's; printed parts in the robot inspector; one registry for
          fitness functions, rewards, executors, commands and benchmarks.</p>
      </description>
    </release>
    <release version="0.5.0" date="2026-12-24">
      <description>
        <p>An assembly sheet for building the robot, RoboGen's pin map, printed parts in the 3D replay, a
          parameters view that reads like the experiment with the run's cost, whole-run CSV tables and
          progress events for scripts, and the final distance measured along the A* route.</p>
      </description>
    </release>
    <release version="0.4.0" date="2026-12-23">
      <description>
        <p>Physics revision 7: the bullet engine has RoboGen's contact model; the recolab engine's solver is
          about 1.4 times as fast with bit-identical results; the workbench follows a run that another
          process is still writing.</p>
      </description>
    </release>
    <release version="0.3.0" date="2026-12-23">
      <description>
        <p>Physics revision 6: servos, contacts and friction solved on the articulated robot; studies (many
          runs from one file, resumable, reported with figures and statistics) and a study view; initial
          parts counted as RoboGen counts them.</p>
      </description>
    </release>
    <release version="0.2.0" date="2026-12-16">
      <description>
        <p>Physics revision 4: robots are built as RoboGen builds them and joints converge; licence, citation,
          man pages, file types and a faster quick start.</p>
      </description>
    </release>
    <release version="0.1.0" date="2026-12-13"/>
  </releases>
</component>
