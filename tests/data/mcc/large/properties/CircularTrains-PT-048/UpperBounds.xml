<?xml version="1.0"?>
<property-set xmlns="http://mcc.lip6.fr/">
  <property>
    <id>CircularTrains-PT-048-UpperBounds-00</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>F25</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-01</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Section_22</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-02</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Section_25</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-03</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Section_32</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-04</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Section_1</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-05</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>F9</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-06</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>F33</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-07</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>F3</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-08</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Section_24</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-09</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>F8</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-10</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Section_16</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-11</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Section_39</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-12</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Section_33</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-13</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>F18</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-14</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>Section_7</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>CircularTrains-PT-048-UpperBounds-15</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>F2</place>
      </place-bound>
    </formula>
  </property>
</property-set>
