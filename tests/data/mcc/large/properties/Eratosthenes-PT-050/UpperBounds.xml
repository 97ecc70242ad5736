<?xml version="1.0"?>
<property-set xmlns="http://mcc.lip6.fr/">
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-00</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p46</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-01</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p34</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-02</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p15</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-03</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p30</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-04</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p25</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-05</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p21</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-06</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p35</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-07</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p5</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-08</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p20</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-09</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p37</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-10</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p34</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-11</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p5</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-12</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p38</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-13</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p6</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-14</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p38</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Eratosthenes-PT-050-UpperBounds-15</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p22</place>
      </place-bound>
    </formula>
  </property>
</property-set>
